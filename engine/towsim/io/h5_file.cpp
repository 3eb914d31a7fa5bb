// Implementation of the towsim HDF5 layer (see h5_file.hpp), on the HDF5 C and HL APIs.
#include "towsim/io/h5_file.hpp"

#include <hdf5.h>
#include <hdf5_hl.h>

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <limits>
#include <mutex>
#include <set>

namespace towsim::io {
namespace {

static_assert(std::is_same_v<hid_t, std::int64_t>, "H5File stores hid_t as std::int64_t");
static_assert(sizeof(hsize_t) >= sizeof(std::size_t), "hsize_t must hold any std::size_t");

constexpr std::size_t kChunkThreshold = 1024;        // string datasets larger than this are chunked
constexpr hsize_t kTargetChunkElements = 64 * 1024;  // about 512 KiB of doubles per chunk
constexpr unsigned kGzipLevel = 4;

// HDF5 closes files left open when the process exits; after a failed write (a full disk) that close
// fails again inside the library and crashes it (HDF5 1.10: segfault in H5F__close_cb). towsim closes
// every file itself, so the library's exit handler is switched off before its first use.
[[maybe_unused]] const bool kNoAtExit = [] {
  H5dont_atexit();
  return true;
}();

// One mutex for the whole library: it makes compound operations (check, then create) atomic
// and keeps the non-thread-safe HL dimension-scale calls to one thread at a time.
std::recursive_mutex& library_mutex() {
  static std::recursive_mutex mutex;
  return mutex;
}

// Held for the duration of every public call: takes the library mutex and switches off the
// automatic printing of the HDF5 error stack, restoring the previous handler on exit.
class ApiGuard {
 public:
  ApiGuard() : lock_(library_mutex()) {
    H5Eget_auto2(H5E_DEFAULT, &func_, &data_);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  ~ApiGuard() { H5Eset_auto2(H5E_DEFAULT, func_, data_); }
  ApiGuard(const ApiGuard&) = delete;
  ApiGuard& operator=(const ApiGuard&) = delete;

 private:
  std::lock_guard<std::recursive_mutex> lock_;
  H5E_auto2_t func_ = nullptr;
  void* data_ = nullptr;
};

// Owns one HDF5 identifier and closes it with the matching H5?close function.
template <herr_t (*Close)(hid_t)>
class Handle {
 public:
  Handle() = default;
  explicit Handle(hid_t id) : id_(id) {}
  Handle(Handle&& other) noexcept : id_(std::exchange(other.id_, H5I_INVALID_HID)) {}
  Handle& operator=(Handle&& other) noexcept {
    if (this != &other) {
      reset();
      id_ = std::exchange(other.id_, H5I_INVALID_HID);
    }
    return *this;
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle() { reset(); }

  hid_t get() const { return id_; }
  hid_t release() noexcept { return std::exchange(id_, H5I_INVALID_HID); }
  void reset() noexcept {
    if (id_ >= 0) Close(id_);
    id_ = H5I_INVALID_HID;
  }

 private:
  hid_t id_ = H5I_INVALID_HID;
};

using Object = Handle<H5Oclose>;
using Dataset = Handle<H5Dclose>;
using Attribute = Handle<H5Aclose>;
using Space = Handle<H5Sclose>;
using Type = Handle<H5Tclose>;
using PropList = Handle<H5Pclose>;

// Description of the innermost (most specific) entry of the current HDF5 error stack, then
// clears the stack.
std::string hdf5_detail() {
  struct Innermost {
    std::string desc;
    hid_t minor = H5I_INVALID_HID;
    bool seen = false;
  } first;
  auto take_first = [](unsigned, const H5E_error2_t* err, void* data) -> herr_t {
    auto* out = static_cast<Innermost*>(data);
    if (!out->seen && err != nullptr) {
      out->seen = true;
      out->desc = err->desc != nullptr ? err->desc : "";
      out->minor = err->min_num;
    }
    return 0;
  };
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, take_first, &first);
  std::string text = first.desc;
  if (first.seen) {
    char minor[256] = {};
    if (H5Eget_msg(first.minor, nullptr, minor, sizeof minor) > 0 && minor[0] != '\0') {
      text += text.empty() ? std::string(minor) : " [" + std::string(minor) + "]";
    }
  }
  H5Eclear2(H5E_DEFAULT);
  // A failed system call: HDF5's text holds time, descriptor and buffer addresses; keep the reason.
  if (const auto at = text.find("error message = '"); at != std::string::npos) {
    const auto from = at + 17, to = text.find('\'', from);
    if (to != std::string::npos) text = "write failed: " + text.substr(from, to - from);
  }
  return text;
}

// Where an operation happens (file, object and optionally attribute), for error messages,
// plus checks that turn failed HDF5 return values into std::runtime_error.
struct Where {
  std::string file;
  std::string obj;
  std::string attr;

  std::string message(const std::string& what) const {
    std::string m = "towsim::io: " + what + " (file '" + file + "', object '" + obj + "'";
    if (!attr.empty()) m += ", attribute '" + attr + "'";
    return m + ")";
  }
  [[noreturn]] void fail(const std::string& what) const { throw std::runtime_error(message(what)); }
  [[noreturn]] void fail_h5(const std::string& what) const {
    const std::string detail = hdf5_detail();
    throw std::runtime_error(message(what) + (detail.empty() ? "" : ": " + detail));
  }
  hid_t id(hid_t value, const std::string& what) const {
    if (value < 0) fail_h5(what);
    return value;
  }
  void ok(herr_t value, const std::string& what) const {
    if (value < 0) fail_h5(what);
  }
  bool yes(htri_t value, const std::string& what) const {
    if (value < 0) fail_h5(what);
    return value > 0;
  }
};

// Canonical absolute form of an object path: "/a/b" (empty and "." components dropped).
std::string normalize(const std::string& path, const std::string& file) {
  if (path.empty()) Where{file, path, {}}.fail("empty object path");
  std::string out;
  std::size_t begin = 0;
  while (begin <= path.size()) {
    std::size_t end = path.find('/', begin);
    if (end == std::string::npos) end = path.size();
    const std::string part = path.substr(begin, end - begin);
    if (!part.empty() && part != ".") out += "/" + part;
    begin = end + 1;
  }
  return out.empty() ? "/" : out;
}

// True when `s` is well-formed UTF-8 without NUL bytes (HDF5 strings are NUL-terminated).
bool valid_utf8(const std::string& s) {
  std::size_t i = 0;
  while (i < s.size()) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c == 0) return false;
    if (c < 0x80) {
      ++i;
      continue;
    }
    std::size_t len = 0;
    std::uint32_t cp = 0;
    if ((c & 0xE0) == 0xC0) {
      len = 2;
      cp = c & 0x1Fu;
    } else if ((c & 0xF0) == 0xE0) {
      len = 3;
      cp = c & 0x0Fu;
    } else if ((c & 0xF8) == 0xF0) {
      len = 4;
      cp = c & 0x07u;
    } else {
      return false;
    }
    if (i + len > s.size()) return false;
    for (std::size_t k = 1; k < len; ++k) {
      const auto d = static_cast<unsigned char>(s[i + k]);
      if ((d & 0xC0) != 0x80) return false;
      cp = (cp << 6) | (d & 0x3Fu);
    }
    const bool overlong = (len == 2 && cp < 0x80) || (len == 3 && cp < 0x800) ||
                          (len == 4 && cp < 0x10000);
    if (overlong || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return false;
    i += len;
  }
  return true;
}

void require_text(const Where& w, const std::string& value, const std::string& what) {
  if (!valid_utf8(value)) w.fail(what + " is not valid UTF-8 or contains a NUL byte");
}

void require_units(const Where& w, const std::string& units) {
  if (units.empty()) w.fail("units must not be empty (use \"1\" for dimensionless)");
  require_text(w, units, "units");
}

// Variable-length UTF-8 string type (h5py reads it as str).
Type vlen_utf8(const Where& w) {
  Type t(w.id(H5Tcopy(H5T_C_S1), "cannot create string type"));
  w.ok(H5Tset_size(t.get(), H5T_VARIABLE), "cannot create string type");
  w.ok(H5Tset_cset(t.get(), H5T_CSET_UTF8), "cannot create string type");
  return t;
}

// Link creation properties: create missing parent groups, UTF-8 link names.
PropList link_props(const Where& w) {
  PropList lcpl(w.id(H5Pcreate(H5P_LINK_CREATE), "cannot create link properties"));
  w.ok(H5Pset_create_intermediate_group(lcpl.get(), 1), "cannot create link properties");
  w.ok(H5Pset_char_encoding(lcpl.get(), H5T_CSET_UTF8), "cannot create link properties");
  return lcpl;
}

// Transfer properties for `n` elements of a string type: a conversion buffer sized to them. HDF5's
// default buffer is 1 MiB, zeroed at every string read or write, which cost a study about 15 % of its
// time in its case files' few event strings.
PropList string_transfer_props(const Where& w, std::size_t n) {
  constexpr std::size_t kBytesPerString = 32;  // more than a variable-length element's 16 bytes
  PropList dxpl(w.id(H5Pcreate(H5P_DATASET_XFER), "cannot create transfer properties"));
  const std::size_t bytes = std::min<std::size_t>(std::max<std::size_t>(n, 1) * kBytesPerString, 1 << 20);
  w.ok(H5Pset_buffer(dxpl.get(), bytes, nullptr, nullptr), "cannot create transfer properties");
  return dxpl;
}

std::vector<hsize_t> extent(const Where& w, hid_t space) {
  const int rank = H5Sget_simple_extent_ndims(space);
  if (rank < 0) w.fail_h5("cannot read dataspace");
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
  if (rank > 0) w.ok(H5Sget_simple_extent_dims(space, dims.data(), nullptr), "cannot read dataspace");
  return dims;
}

std::size_t element_count(const Where& w, hid_t space) {
  const hssize_t n = H5Sget_simple_extent_npoints(space);
  if (n < 0) w.fail_h5("cannot read dataspace");
  return static_cast<std::size_t>(n);
}

// Converts user dims to HDF5 dims, checking that their product equals the data size.
std::vector<hsize_t> checked_dims(const Where& w, const std::vector<std::size_t>& dims,
                                  std::size_t size) {
  std::size_t product = 1;
  for (std::size_t d : dims) {
    if (d != 0 && product > std::numeric_limits<std::size_t>::max() / d) {
      w.fail("dims overflow");
    }
    product *= d;
  }
  if (product != size) {
    w.fail("dims product " + std::to_string(product) + " does not match data size " +
           std::to_string(size));
  }
  return {dims.begin(), dims.end()};
}

// Chunk shape for a large dataset: halve the longest dimension until the chunk is small enough.
std::vector<hsize_t> chunk_shape(std::vector<hsize_t> chunk) {
  auto product = [&chunk] {
    hsize_t p = 1;
    for (hsize_t d : chunk) p *= d;
    return p;
  };
  while (product() > kTargetChunkElements) {
    auto longest = std::max_element(chunk.begin(), chunk.end());
    *longest = (*longest + 1) / 2;
  }
  return chunk;
}

Object open_object(hid_t file, const Where& w) {
  return Object(w.id(H5Oopen(file, w.obj.c_str(), H5P_DEFAULT), "cannot open object"));
}

Dataset open_dataset(hid_t file, const Where& w) {
  return Dataset(w.id(H5Dopen2(file, w.obj.c_str(), H5P_DEFAULT), "cannot open dataset"));
}

bool object_exists(hid_t file, const std::string& path) {
  if (path == "/") return true;
  // Check every prefix: H5Lexists needs all intermediate links to exist.
  std::size_t pos = 0;
  while (true) {
    pos = path.find('/', pos + 1);
    const std::string prefix = path.substr(0, pos);
    if (H5Lexists(file, prefix.c_str(), H5P_DEFAULT) <= 0) return false;
    if (pos == std::string::npos) break;
  }
  return H5Oexists_by_name(file, path.c_str(), H5P_DEFAULT) > 0;
}

// Creates (replacing) attribute w.attr on `obj` and writes `buf` (nullptr: leave empty).
void write_attribute(hid_t obj, const Where& w, hid_t file_type, hid_t mem_type, hid_t space,
                     const void* buf) {
  if (w.attr.empty()) w.fail("empty attribute name");
  require_text(w, w.attr, "attribute name");
  if (w.attr == "DIMENSION_LIST" || w.attr == "REFERENCE_LIST") {
    w.fail("attribute name is reserved for dimension scales");
  }
  if (w.yes(H5Aexists(obj, w.attr.c_str()), "cannot query attribute")) {
    w.ok(H5Adelete(obj, w.attr.c_str()), "cannot replace attribute");
  }
  PropList acpl(w.id(H5Pcreate(H5P_ATTRIBUTE_CREATE), "cannot create attribute properties"));
  w.ok(H5Pset_char_encoding(acpl.get(), H5T_CSET_UTF8), "cannot create attribute properties");
  Attribute attr(w.id(H5Acreate2(obj, w.attr.c_str(), file_type, space, acpl.get(), H5P_DEFAULT),
                      "cannot create attribute"));
  if (buf != nullptr) w.ok(H5Awrite(attr.get(), mem_type, buf), "cannot write attribute");
}

void write_string_attribute(hid_t obj, const Where& w, const std::string& value) {
  require_text(w, value, "attribute value");
  Type type = vlen_utf8(w);
  Space space(w.id(H5Screate(H5S_SCALAR), "cannot create dataspace"));
  const char* ptr = value.c_str();
  write_attribute(obj, w, type.get(), type.get(), space.get(), &ptr);
}

Attribute open_attribute(hid_t obj, const Where& w) {
  if (!w.yes(H5Aexists(obj, w.attr.c_str()), "cannot query attribute")) {
    w.fail("attribute not found");
  }
  return Attribute(w.id(H5Aopen(obj, w.attr.c_str(), H5P_DEFAULT), "cannot open attribute"));
}

// Reads `n` strings (fixed or variable length) through `read(mem_type, buffer)`.
template <class ReadFn>
std::vector<std::string> read_string_values(const Where& w, hid_t file_type, hid_t space,
                                            std::size_t n, ReadFn read) {
  if (H5Tget_class(file_type) != H5T_STRING) w.fail("does not hold strings");
  std::vector<std::string> out;
  out.reserve(n);
  if (n == 0) return out;
  const H5T_cset_t cset = H5Tget_cset(file_type);
  if (cset < 0) w.fail_h5("cannot read string type");
  if (w.yes(H5Tis_variable_str(file_type), "cannot read string type")) {
    Type mem(w.id(H5Tcopy(H5T_C_S1), "cannot create string type"));
    w.ok(H5Tset_size(mem.get(), H5T_VARIABLE), "cannot create string type");
    w.ok(H5Tset_cset(mem.get(), cset), "cannot create string type");
    std::vector<char*> buf(n, nullptr);
    // HDF5 allocates the strings; give them back however this scope ends.
    struct Reclaim {
      hid_t type, space;
      std::vector<char*>& buf;
      ~Reclaim() { H5Dvlen_reclaim(type, space, H5P_DEFAULT, buf.data()); }
    } reclaim{mem.get(), space, buf};
    w.ok(read(mem.get(), buf.data()), "cannot read strings");
    for (const char* p : buf) out.emplace_back(p != nullptr ? p : "");
  } else {
    const std::size_t size = H5Tget_size(file_type);
    if (size == 0) w.fail_h5("cannot read string type");
    Type mem(w.id(H5Tcopy(file_type), "cannot create string type"));
    std::vector<char> buf(n * size);
    w.ok(read(mem.get(), buf.data()), "cannot read strings");
    const bool space_padded = H5Tget_strpad(file_type) == H5T_STR_SPACEPAD;
    for (std::size_t i = 0; i < n; ++i) {
      const char* p = buf.data() + i * size;
      std::size_t len = space_padded ? size : strnlen(p, size);
      while (space_padded && len > 0 && p[len - 1] == ' ') --len;
      out.emplace_back(p, len);
    }
  }
  return out;
}

std::vector<std::string> read_attribute_strings(hid_t obj, const Where& w) {
  Attribute attr = open_attribute(obj, w);
  Type type(w.id(H5Aget_type(attr.get()), "cannot read attribute type"));
  Space space(w.id(H5Aget_space(attr.get()), "cannot read attribute dataspace"));
  const std::size_t n = element_count(w, space.get());
  return read_string_values(w, type.get(), space.get(), n, [&](hid_t mem, void* buf) {
    return H5Aread(attr.get(), mem, buf);
  });
}

// Reads a one-element numeric attribute converted to `mem_type`.
template <class T>
T read_numeric_attribute(hid_t obj, const Where& w, hid_t mem_type, bool allow_float) {
  Attribute attr = open_attribute(obj, w);
  Type type(w.id(H5Aget_type(attr.get()), "cannot read attribute type"));
  Space space(w.id(H5Aget_space(attr.get()), "cannot read attribute dataspace"));
  const H5T_class_t cls = H5Tget_class(type.get());
  if (cls != H5T_INTEGER && !(allow_float && cls == H5T_FLOAT)) {
    w.fail(allow_float ? "attribute is not numeric" : "attribute is not an integer");
  }
  if (element_count(w, space.get()) != 1) w.fail("attribute does not hold exactly one value");
  T value{};
  w.ok(H5Aread(attr.get(), mem_type, &value), "cannot read attribute");
  return value;
}

// How a dataset is stored. Chunked: with a Fletcher-32 checksum of each chunk (numbers), after shuffle and
// gzip when compressed. Compact: the data in the object header, under its metadata checksum (a scalar,
// which cannot be chunked). Contiguous: small text (HDF5 takes no checksum filter on variable-length text)
// and empty datasets.
enum class Storage { contiguous, compact, chunked, chunked_compressed };

// Creates the dataset w.obj (which must not exist yet) with its "units" attribute (none for strings:
// `units` empty, which only the string writers pass).
Dataset create_dataset(hid_t file, const Where& w, hid_t file_type,
                       const std::vector<hsize_t>& dims, const std::vector<hsize_t>& maxdims,
                       const std::vector<hsize_t>& chunk, Storage storage, const std::string& units,
                       hid_t dapl = H5P_DEFAULT) {
  const bool text = H5Tget_class(file_type) == H5T_STRING;
  if (!text) require_units(w, units);
  if (w.obj == "/") w.fail("the root group cannot be a dataset");
  if (object_exists(file, w.obj)) w.fail("object already exists");
  Space space(w.id(dims.empty() ? H5Screate(H5S_SCALAR)
                                : H5Screate_simple(static_cast<int>(dims.size()), dims.data(),
                                                   maxdims.empty() ? nullptr : maxdims.data()),
                   "cannot create dataspace"));
  PropList dcpl(w.id(H5Pcreate(H5P_DATASET_CREATE), "cannot create dataset properties"));
  if (storage == Storage::compact) w.ok(H5Pset_layout(dcpl.get(), H5D_COMPACT), "cannot set the compact layout");
  if (storage == Storage::chunked || storage == Storage::chunked_compressed) {
    w.ok(H5Pset_chunk(dcpl.get(), static_cast<int>(chunk.size()), chunk.data()),
         "cannot set chunking");
    if (storage == Storage::chunked_compressed) {
      w.ok(H5Pset_shuffle(dcpl.get()), "cannot set shuffle filter");
      w.ok(H5Pset_deflate(dcpl.get(), kGzipLevel), "cannot set gzip filter");
    }
    // A checksum of every chunk (its stored bytes): a damaged chunk fails to read instead of reading as
    // other numbers. HDF5 takes no filter on variable-length strings (references into its global heap).
    if (H5Tis_variable_str(file_type) <= 0)
      w.ok(H5Pset_fletcher32(dcpl.get()), "cannot set the Fletcher-32 checksum filter");
  }
  PropList lcpl = link_props(w);
  Dataset dset(w.id(H5Dcreate2(file, w.obj.c_str(), file_type, space.get(), lcpl.get(),
                               dcpl.get(), dapl),
                    "cannot create dataset"));
  try {
    if (!text) write_string_attribute(dset.get(), Where{w.file, w.obj, "units"}, units);
  } catch (...) {
    dset.reset();
    H5Ldelete(file, w.obj.c_str(), H5P_DEFAULT);
    throw;
  }
  return dset;
}

// Creates a whole dataset and writes `n` elements from `buf`; on failure nothing is left behind.
void write_dataset(hid_t file, const Where& w, hid_t file_type, hid_t mem_type,
                   const std::vector<hsize_t>& dims, std::size_t n, const void* buf,
                   const std::string& units, bool compress = true) {
  // Every number is under a checksum (create_dataset): a scalar in the object header, an array chunked at
  // any size (uncompressed where asked: small staging files). Text is chunked and compressed only when large
  // (HDF5 takes no checksum on it, and deflate gains nothing on a few strings).
  const bool numeric = H5Tget_class(file_type) != H5T_STRING;
  Storage storage = Storage::contiguous;
  if (numeric && dims.empty()) storage = Storage::compact;
  else if (numeric && n > 0) storage = compress ? Storage::chunked_compressed : Storage::chunked;
  else if (!numeric && compress && n > kChunkThreshold) storage = Storage::chunked_compressed;
  const bool chunked = storage == Storage::chunked || storage == Storage::chunked_compressed;
  const std::vector<hsize_t> chunk = chunked ? chunk_shape(dims) : std::vector<hsize_t>{};
  bool created = false;
  try {
    Dataset dset = create_dataset(file, w, file_type, dims, {}, chunk, storage, units);
    created = true;
    if (n > 0) {
      const PropList dxpl = H5Tget_class(file_type) == H5T_STRING ? string_transfer_props(w, n) : PropList();
      w.ok(H5Dwrite(dset.get(), mem_type, H5S_ALL, H5S_ALL, dxpl.get() >= 0 ? dxpl.get() : H5P_DEFAULT, buf),
           "cannot write dataset");
    }
    // Closing writes the dataset's buffered data: a failure there (a full disk) is an error too.
    w.ok(H5Dclose(dset.release()), "cannot write dataset");
  } catch (...) {
    if (created) H5Ldelete(file, w.obj.c_str(), H5P_DEFAULT);
    throw;
  }
}

// Reads a whole numeric dataset converted to `mem_type`.
template <class T>
std::vector<T> read_numeric(hid_t file, const Where& w, hid_t mem_type, bool allow_float,
                            std::vector<std::size_t>* dims) {
  Dataset dset = open_dataset(file, w);
  Type type(w.id(H5Dget_type(dset.get()), "cannot read dataset type"));
  const H5T_class_t cls = H5Tget_class(type.get());
  if (cls != H5T_INTEGER && !(allow_float && cls == H5T_FLOAT)) {
    w.fail(allow_float ? "dataset is not numeric" : "dataset does not hold integers");
  }
  Space space(w.id(H5Dget_space(dset.get()), "cannot read dataspace"));
  const std::vector<hsize_t> shape = extent(w, space.get());
  std::vector<T> out(element_count(w, space.get()));
  if (!out.empty()) {
    w.ok(H5Dread(dset.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()),
         "cannot read dataset");
  }
  if (dims != nullptr) dims->assign(shape.begin(), shape.end());
  return out;
}

// H5Ocopy copies the reference-holding dimension-scale attributes (DIMENSION_LIST is a vlen of
// object references) verbatim, so across files they point at garbage and within a file at the
// originals. copy_from therefore records the attachments before copying and rebuilds them after.
struct ScaleLink {
  std::string dataset;  // absolute source path of the dataset
  unsigned dim = 0;
  std::string scale;  // absolute source path of the scale
};

std::string object_name(hid_t id) {
  const ssize_t len = H5Iget_name(id, nullptr, 0);
  if (len <= 0) return {};
  std::string name(static_cast<std::size_t>(len) + 1, '\0');
  if (H5Iget_name(id, name.data(), name.size()) <= 0) return {};
  name.resize(static_cast<std::size_t>(len));
  return name;
}

// Absolute paths of the datasets in the subtree w.obj (the object itself if it is a dataset).
std::vector<std::string> datasets_under(hid_t file, const Where& w) {
  Object obj = open_object(file, w);
  std::vector<std::string> out;
  if (H5Iget_type(obj.get()) == H5I_DATASET) {
    out.push_back(w.obj);
    return out;
  }
  struct Visit {
    std::string base;
    std::vector<std::string>* out;
  } visit{w.obj == "/" ? "" : w.obj, &out};
  auto collect = [](hid_t, const char* name, const H5O_info_t* info, void* data) -> herr_t {
    auto* v = static_cast<Visit*>(data);
    if (info->type == H5O_TYPE_DATASET) v->out->push_back(v->base + "/" + name);
    return 0;
  };
  w.ok(H5Ovisit2(obj.get(), H5_INDEX_NAME, H5_ITER_NATIVE, collect, &visit, H5O_INFO_BASIC),
       "cannot list objects");
  return out;
}

// Scale attachments of the given datasets. Attachments that cannot be resolved (already broken
// references) are skipped.
std::vector<ScaleLink> scale_links(hid_t file, const std::vector<std::string>& datasets) {
  std::vector<ScaleLink> links;
  for (const std::string& path : datasets) {
    Dataset dset(H5Dopen2(file, path.c_str(), H5P_DEFAULT));
    if (dset.get() < 0 || H5DSis_scale(dset.get()) != 0) continue;
    Space space(H5Dget_space(dset.get()));
    const int rank = space.get() < 0 ? -1 : H5Sget_simple_extent_ndims(space.get());
    for (int dim = 0; dim < rank; ++dim) {
      const auto d = static_cast<unsigned>(dim);
      if (H5DSget_num_scales(dset.get(), d) <= 0) continue;
      std::vector<std::string> scales;
      auto collect = [](hid_t, unsigned, hid_t scale, void* data) -> herr_t {
        static_cast<std::vector<std::string>*>(data)->push_back(object_name(scale));
        return 0;
      };
      if (H5DSiterate_scales(dset.get(), d, nullptr, collect, &scales) < 0) continue;
      for (const std::string& scale : scales) {
        if (!scale.empty()) links.push_back({path, d, scale});
      }
    }
  }
  H5Eclear2(H5E_DEFAULT);
  return links;
}

bool same_file(hid_t a, hid_t b) {
  H5O_info_t ia{};
  H5O_info_t ib{};
  return H5Oget_info2(a, &ia, H5O_INFO_BASIC) >= 0 && H5Oget_info2(b, &ib, H5O_INFO_BASIC) >= 0 &&
         ia.fileno == ib.fileno;
}

// After H5Ocopy of src_root to dst_root: drops the copied scale attributes and re-attaches each
// recorded scale, to its copy when it lies inside the copied subtree, otherwise to the original
// (same file only; across files such an attachment is dropped, the dimension label stays).
void rebuild_scales(hid_t dst_file, const Where& w, const std::string& src_root,
                    const std::vector<std::string>& src_datasets,
                    const std::vector<ScaleLink>& links, bool same) {
  const std::size_t strip = src_root == "/" ? 0 : src_root.size();
  auto to_dst = [&](const std::string& p) { return w.obj + p.substr(strip); };
  auto inside = [&](const std::string& p) {
    return src_root == "/" || p == src_root || p.compare(0, src_root.size() + 1, src_root + "/") == 0;
  };
  for (const std::string& path : src_datasets) {
    const Where wd{w.file, to_dst(path), {}};
    Dataset dset = open_dataset(dst_file, wd);
    for (const char* attr : {"DIMENSION_LIST", "REFERENCE_LIST"}) {
      if (wd.yes(H5Aexists(dset.get(), attr), "cannot query attribute")) {
        wd.ok(H5Adelete(dset.get(), attr), "cannot reset dimension scale attribute");
      }
    }
  }
  for (const ScaleLink& link : links) {
    std::string scale_path;
    if (inside(link.scale)) {
      scale_path = to_dst(link.scale);
    } else if (same) {
      scale_path = link.scale;
    } else {
      continue;
    }
    const Where wd{w.file, to_dst(link.dataset), {}};
    Dataset dset = open_dataset(dst_file, wd);
    Dataset scale = open_dataset(dst_file, Where{w.file, scale_path, {}});
    if (!wd.yes(H5DSis_attached(dset.get(), scale.get(), link.dim), "cannot query scale")) {
      wd.ok(H5DSattach_scale(dset.get(), scale.get(), link.dim),
            "cannot re-attach dimension scale '" + scale_path + "'");
    }
  }
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// H5File

H5File::H5File(std::string path, std::int64_t id) : path_(std::move(path)), id_(id) {}

namespace {

// The file format of HDF5 1.10, whose superblock, object headers (with numeric attributes' and compact datasets'
// values) and chunk indexes carry checksums: a damaged file is refused on reading instead of read as other
// values (or stalling libhdf5). h5py, xarray and netCDF-4 readers of HDF5 1.10 or later read it.
PropList checksummed_file_access(const Where& w) {
  PropList fapl(w.id(H5Pcreate(H5P_FILE_ACCESS), "cannot create file access properties"));
  w.ok(H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_V110, H5F_LIBVER_LATEST), "cannot select the HDF5 1.10 file format");
  return fapl;
}

// Bob Jenkins' lookup3 hash (hashlittle, byte by byte), which HDF5 uses for its metadata checksums.
std::uint32_t lookup3(const unsigned char* k, std::size_t length, std::uint32_t initval) {
  const auto rot = [](std::uint32_t x, int n) { return (x << n) | (x >> (32 - n)); };
  std::uint32_t a = 0xdeadbeefu + static_cast<std::uint32_t>(length) + initval, b = a, c = a;
  const auto word = [&](std::size_t i, std::size_t n) {  // n bytes of k from i, little-endian
    std::uint32_t w = 0;
    for (std::size_t j = 0; j < n; ++j) w |= static_cast<std::uint32_t>(k[i + j]) << (8 * j);
    return w;
  };
  for (; length > 12; length -= 12, k += 12) {
    a += word(0, 4);
    b += word(4, 4);
    c += word(8, 4);
    a -= c; a ^= rot(c, 4);  c += b;
    b -= a; b ^= rot(a, 6);  a += c;
    c -= b; c ^= rot(b, 8);  b += a;
    a -= c; a ^= rot(c, 16); c += b;
    b -= a; b ^= rot(a, 19); a += c;
    c -= b; c ^= rot(b, 4);  b += a;
  }
  if (length == 0) return c;
  a += word(0, std::min<std::size_t>(length, 4));
  if (length > 4) b += word(4, std::min<std::size_t>(length - 4, 4));
  if (length > 8) c += word(8, length - 8);
  c ^= b; c -= rot(b, 14);
  a ^= c; a -= rot(c, 11);
  b ^= a; b -= rot(a, 25);
  c ^= b; c -= rot(b, 16);
  a ^= c; a -= rot(c, 4);
  b ^= a; b -= rot(a, 14);
  c ^= b; c -= rot(b, 24);
  return c;
}

// HDF5 before 2.0 clears the file's status flags in the image H5Fget_file_image returns without updating
// the superblock's checksum (HDFGroup/hdf5 issue 1915), so a version 2 or 3 superblock (the 1.8 format
// and later) would fail its check on reading. The checksum covers the superblock up to itself: signature
// (8 bytes), version, offset size O, length size, flags, then four addresses of O bytes.
void repair_superblock_checksum(std::vector<unsigned char>& image) {
  if (image.size() < 12 || image[8] < 2) return;
  const std::size_t at = 12 + 4 * static_cast<std::size_t>(image[9]);
  if (image.size() < at + 4) return;
  const std::uint32_t sum = lookup3(image.data(), at, 0);
  for (int j = 0; j < 4; ++j) image[at + j] = static_cast<unsigned char>(sum >> (8 * j));
}

}  // namespace

H5File H5File::create(const std::string& path) {
  ApiGuard guard;
  const Where w{path, "/", {}};
  PropList fapl = checksummed_file_access(w);
  const hid_t id = w.id(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get()), "cannot create HDF5 file");
  return H5File(path, id);
}

H5File H5File::create_in_memory(const std::string& path) {
  ApiGuard guard;
  const Where w{path, "/", {}};
  PropList fapl = checksummed_file_access(w);
  w.ok(H5Pset_fapl_core(fapl.get(), 64 * 1024, 0), "cannot select the in-memory file driver");
  const hid_t id = w.id(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get()),
                        "cannot create in-memory HDF5 file");
  H5File f(path, id);
  f.in_memory_ = true;
  return f;
}

void H5File::commit(const std::string& path) {
  std::vector<unsigned char> image;
  {
    ApiGuard guard;
    const Where w{path_, "/", {}};
    if (!in_memory_) w.fail("commit() needs a file made by create_in_memory()");
    const hid_t id = id_checked("/");
    w.ok(H5Fflush(id, H5F_SCOPE_GLOBAL), "cannot flush in-memory file");
    const ssize_t size = H5Fget_file_image(id, nullptr, 0);
    if (size <= 0) w.fail_h5("cannot get the file image");
    image.resize(static_cast<std::size_t>(size));
    if (H5Fget_file_image(id, image.data(), image.size()) != size) w.fail_h5("cannot copy the file image");
    repair_superblock_checksum(image);
  }
  close();
  write_file_checked(path, image.data(), image.size());
}

void H5File::close_checked() {
  if (id_ < 0) return;
  ApiGuard guard;
  const herr_t rc = H5Fclose(std::exchange(id_, -1));
  if (rc < 0) {
    const std::string detail = hdf5_detail();
    throw WriteError("cannot write '" + path_ + "' (closing the file failed: " + detail + ")");
  }
}

void make_parent_folder(const std::string& path) {
  std::error_code ec;
  if (const auto dir = std::filesystem::path(path).parent_path(); !dir.empty()) {
    std::filesystem::create_directories(dir, ec);
    if (ec) throw WriteError("cannot create the folder " + dir.string() + ": " + ec.message());
  }
}

std::string output_file_problem(const std::string& path) {
  if (path.empty()) return "the output file name is empty";
  std::error_code ec;
  if (path.back() == '/' || std::filesystem::is_directory(path, ec)) return "'" + path + "' is a directory; give a file name";
  const std::filesystem::file_status st = std::filesystem::symlink_status(path, ec);
  if (std::filesystem::exists(st) && !std::filesystem::is_regular_file(st) && !std::filesystem::is_symlink(st))
    return "'" + path + "' exists and is not a regular file; give a file name";
  return "";
}

void write_file_checked(const std::string& path, const void* bytes, std::size_t size) {
  const auto fail = [&](const std::string& what, int err) {
    ::unlink(path.c_str());
    throw WriteError("cannot write '" + path + "': " + what + ": " + std::strerror(err));
  };
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    const int err = errno;
    throw WriteError("cannot create '" + path + "': " + std::strerror(err));
  }
  const auto* p = static_cast<const unsigned char*>(bytes);
  std::size_t done = 0;
  while (done < size) {
    const ssize_t n = ::write(fd, p + done, size - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int err = n < 0 ? errno : ENOSPC;
      ::close(fd);
      fail("wrote " + std::to_string(done) + " of " + std::to_string(size) + " bytes", err);
    }
    done += static_cast<std::size_t>(n);
  }
  if (::close(fd) != 0) fail("closing the file failed", errno);
}

H5File H5File::open_read(const std::string& path) {
  ApiGuard guard;
  const Where w{path, "/", {}};
  const hid_t id = w.id(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT),
                        "cannot open HDF5 file for reading");
  return H5File(path, id);
}

H5File H5File::open_rw(const std::string& path) {
  ApiGuard guard;
  const Where w{path, "/", {}};
  const hid_t id = w.id(H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT),
                        "cannot open HDF5 file for writing");
  return H5File(path, id);
}

H5File::H5File(H5File&& other) noexcept
    : path_(std::move(other.path_)), id_(std::exchange(other.id_, -1)), in_memory_(other.in_memory_) {}

H5File& H5File::operator=(H5File&& other) noexcept {
  if (this != &other) {
    close();
    path_ = std::move(other.path_);
    id_ = std::exchange(other.id_, -1);
    in_memory_ = other.in_memory_;
  }
  return *this;
}

H5File::~H5File() { close(); }

void H5File::close() noexcept {
  if (id_ < 0) return;
  try {
    ApiGuard guard;
    H5Fclose(id_);
  } catch (...) {
  }
  id_ = -1;
}

const std::string& H5File::path() const { return path_; }

std::int64_t H5File::id_checked(const std::string& obj) const {
  if (id_ < 0) Where{path_, obj, {}}.fail("file is not open");
  return id_;
}

void H5File::create_group(const std::string& group_path) {
  ApiGuard guard;
  const Where w{path_, normalize(group_path, path_), {}};
  const hid_t file = id_checked(w.obj);
  if (object_exists(file, w.obj)) {
    Object obj = open_object(file, w);
    if (H5Iget_type(obj.get()) != H5I_GROUP) w.fail("object exists and is not a group");
    return;
  }
  PropList lcpl = link_props(w);
  Handle<H5Gclose> group(w.id(
      H5Gcreate2(file, w.obj.c_str(), lcpl.get(), H5P_DEFAULT, H5P_DEFAULT), "cannot create group"));
}

bool H5File::exists(const std::string& object_path) const {
  ApiGuard guard;
  const std::string obj = normalize(object_path, path_);
  const bool found = object_exists(id_checked(obj), obj);
  H5Eclear2(H5E_DEFAULT);
  return found;
}

void H5File::set_attr(const std::string& obj, const std::string& name, const std::string& value) {
  ApiGuard guard;
  const Where w{path_, normalize(obj, path_), name};
  Object target = open_object(id_checked(w.obj), w);
  write_string_attribute(target.get(), w, value);
}

void H5File::set_attr(const std::string& obj, const std::string& name, double value) {
  ApiGuard guard;
  const Where w{path_, normalize(obj, path_), name};
  Object target = open_object(id_checked(w.obj), w);
  Space space(w.id(H5Screate(H5S_SCALAR), "cannot create dataspace"));
  write_attribute(target.get(), w, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, space.get(), &value);
}

void H5File::set_attr(const std::string& obj, const std::string& name, long long value) {
  ApiGuard guard;
  const Where w{path_, normalize(obj, path_), name};
  Object target = open_object(id_checked(w.obj), w);
  Space space(w.id(H5Screate(H5S_SCALAR), "cannot create dataspace"));
  write_attribute(target.get(), w, H5T_STD_I64LE, H5T_NATIVE_LLONG, space.get(), &value);
}

void H5File::set_attr_strings(const std::string& obj, const std::string& name,
                              const std::vector<std::string>& values) {
  ApiGuard guard;
  const Where w{path_, normalize(obj, path_), name};
  for (const std::string& v : values) require_text(w, v, "attribute value");
  Object target = open_object(id_checked(w.obj), w);
  Type type = vlen_utf8(w);
  const hsize_t n = values.size();
  Space space(w.id(H5Screate_simple(1, &n, nullptr), "cannot create dataspace"));
  std::vector<const char*> ptrs;
  ptrs.reserve(values.size());
  for (const std::string& v : values) ptrs.push_back(v.c_str());
  write_attribute(target.get(), w, type.get(), type.get(), space.get(),
                  ptrs.empty() ? nullptr : ptrs.data());
}

bool H5File::has_attr(const std::string& obj, const std::string& name) const {
  ApiGuard guard;
  const Where w{path_, normalize(obj, path_), name};
  Object target = open_object(id_checked(w.obj), w);
  return w.yes(H5Aexists(target.get(), name.c_str()), "cannot query attribute");
}

std::string H5File::attr_string(const std::string& obj, const std::string& name) const {
  ApiGuard guard;
  const Where w{path_, normalize(obj, path_), name};
  Object target = open_object(id_checked(w.obj), w);
  std::vector<std::string> values = read_attribute_strings(target.get(), w);
  if (values.size() != 1) w.fail("attribute does not hold exactly one string");
  return values.front();
}

double H5File::attr_double(const std::string& obj, const std::string& name) const {
  ApiGuard guard;
  const Where w{path_, normalize(obj, path_), name};
  Object target = open_object(id_checked(w.obj), w);
  return read_numeric_attribute<double>(target.get(), w, H5T_NATIVE_DOUBLE, true);
}

long long H5File::attr_int(const std::string& obj, const std::string& name) const {
  ApiGuard guard;
  const Where w{path_, normalize(obj, path_), name};
  Object target = open_object(id_checked(w.obj), w);
  return read_numeric_attribute<long long>(target.get(), w, H5T_NATIVE_LLONG, false);
}

std::vector<std::string> H5File::attr_strings(const std::string& obj,
                                              const std::string& name) const {
  ApiGuard guard;
  const Where w{path_, normalize(obj, path_), name};
  Object target = open_object(id_checked(w.obj), w);
  return read_attribute_strings(target.get(), w);
}

void H5File::write(const std::string& path, const std::vector<double>& data,
                   const std::vector<std::size_t>& dims, const std::string& units) {
  write_doubles(path, data, dims, units, true);
}

void H5File::write_uncompressed(const std::string& path, const std::vector<double>& data,
                                const std::vector<std::size_t>& dims, const std::string& units) {
  write_doubles(path, data, dims, units, false);
}

void H5File::write_doubles(const std::string& path, const std::vector<double>& data,
                           const std::vector<std::size_t>& dims, const std::string& units, bool compress) {
  ApiGuard guard;
  const Where w{path_, normalize(path, path_), {}};
  const hid_t file = id_checked(w.obj);
  write_dataset(file, w, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, checked_dims(w, dims, data.size()),
                data.size(), data.data(), units, compress);
}

void H5File::write(const std::string& path, const std::vector<long long>& data,
                   const std::vector<std::size_t>& dims, const std::string& units) {
  ApiGuard guard;
  const Where w{path_, normalize(path, path_), {}};
  const hid_t file = id_checked(w.obj);
  write_dataset(file, w, H5T_STD_I64LE, H5T_NATIVE_LLONG, checked_dims(w, dims, data.size()),
                data.size(), data.data(), units);
}

void H5File::write_strings(const std::string& path, const std::vector<std::string>& data) {
  ApiGuard guard;
  const Where w{path_, normalize(path, path_), {}};
  const hid_t file = id_checked(w.obj);
  for (const std::string& s : data) require_text(w, s, "string value");
  std::vector<const char*> ptrs;
  ptrs.reserve(data.size());
  for (const std::string& s : data) ptrs.push_back(s.c_str());
  Type type = vlen_utf8(w);
  write_dataset(file, w, type.get(), type.get(), {static_cast<hsize_t>(data.size())}, data.size(),
                ptrs.data(), "");
}

void H5File::write_string(const std::string& path, const std::string& value) {
  ApiGuard guard;
  const Where w{path_, normalize(path, path_), {}};
  const hid_t file = id_checked(w.obj);
  require_text(w, value, "string value");
  const char* ptr = value.c_str();
  Type type = vlen_utf8(w);
  write_dataset(file, w, type.get(), type.get(), {}, 1, &ptr, "");
}

std::vector<double> H5File::read_doubles(const std::string& path,
                                         std::vector<std::size_t>* dims) const {
  ApiGuard guard;
  const Where w{path_, normalize(path, path_), {}};
  return read_numeric<double>(id_checked(w.obj), w, H5T_NATIVE_DOUBLE, true, dims);
}

std::vector<long long> H5File::read_ints(const std::string& path,
                                         std::vector<std::size_t>* dims) const {
  ApiGuard guard;
  const Where w{path_, normalize(path, path_), {}};
  return read_numeric<long long>(id_checked(w.obj), w, H5T_NATIVE_LLONG, false, dims);
}

std::vector<std::string> H5File::read_strings(const std::string& path) const {
  ApiGuard guard;
  const Where w{path_, normalize(path, path_), {}};
  Dataset dset = open_dataset(id_checked(w.obj), w);
  Type type(w.id(H5Dget_type(dset.get()), "cannot read dataset type"));
  Space space(w.id(H5Dget_space(dset.get()), "cannot read dataspace"));
  const std::size_t n = element_count(w, space.get());
  const PropList dxpl = string_transfer_props(w, n);
  return read_string_values(w, type.get(), space.get(), n, [&](hid_t mem, void* buf) {
    return H5Dread(dset.get(), mem, H5S_ALL, H5S_ALL, dxpl.get(), buf);
  });
}

std::vector<std::size_t> H5File::shape(const std::string& dataset_path) const {
  ApiGuard guard;
  const Where w{path_, normalize(dataset_path, path_), {}};
  Dataset dset = open_dataset(id_checked(w.obj), w);
  Space space(w.id(H5Dget_space(dset.get()), "cannot read dataspace"));
  const std::vector<hsize_t> dims = extent(w, space.get());
  return {dims.begin(), dims.end()};
}

void H5File::attach_scale(const std::string& dataset_path, unsigned dim,
                          const std::string& scale_path, const std::string& name) {
  ApiGuard guard;
  const Where w{path_, normalize(dataset_path, path_), {}};
  const Where ws{path_, normalize(scale_path, path_), {}};
  const hid_t file = id_checked(w.obj);
  if (name.empty()) ws.fail("dimension scale name must not be empty");
  require_text(ws, name, "dimension scale name");
  if (w.obj == ws.obj) w.fail("a dataset cannot be its own dimension scale");

  Dataset dset = open_dataset(file, w);
  Dataset scale = open_dataset(file, ws);
  Space dspace(w.id(H5Dget_space(dset.get()), "cannot read dataspace"));
  Space sspace(ws.id(H5Dget_space(scale.get()), "cannot read dataspace"));
  const std::vector<hsize_t> ddims = extent(w, dspace.get());
  const std::vector<hsize_t> sdims = extent(ws, sspace.get());
  if (dim >= ddims.size()) {
    w.fail("dimension " + std::to_string(dim) + " out of range for rank " +
           std::to_string(ddims.size()));
  }
  if (sdims.size() != 1) ws.fail("a dimension scale must be one-dimensional");
  if (sdims[0] != ddims[dim]) {
    ws.fail("scale length " + std::to_string(sdims[0]) + " does not match dimension " +
            std::to_string(dim) + " of '" + w.obj + "' (" + std::to_string(ddims[dim]) + ")");
  }
  if (w.yes(H5DSis_scale(dset.get()), "cannot query dimension scale")) {
    w.fail("dataset is itself a dimension scale");
  }

  // Both queries below are skipped where their answer is known: H5DSis_attached dereferences every entry
  // of the scale's reference list (the run file's 70 history channels on one time axis made the attaches
  // quadratic, 10 % of `towsim run`), and a dataset with no DIMENSION_LIST has no scale attached.
  if (!w.yes(H5DSis_scale(scale.get()), "cannot query dimension scale"))
    ws.ok(H5DSset_scale(scale.get(), name.c_str()), "cannot make dataset a dimension scale");
  const bool listed = w.yes(H5Aexists(dset.get(), "DIMENSION_LIST"), "cannot query dimension list");
  if (!listed || !w.yes(H5DSis_attached(dset.get(), scale.get(), dim), "cannot query dimension scale")) {
    w.ok(H5DSattach_scale(dset.get(), scale.get(), dim),
         "cannot attach dimension scale '" + ws.obj + "'");
  }
}

void H5File::make_scale(const std::string& scale_path, const std::string& name) {
  ApiGuard guard;
  const Where ws{path_, normalize(scale_path, path_), {}};
  if (name.empty()) ws.fail("dimension scale name must not be empty");
  require_text(ws, name, "dimension scale name");
  Dataset scale = open_dataset(id_checked(ws.obj), ws);
  Space space(ws.id(H5Dget_space(scale.get()), "cannot read dataspace"));
  if (extent(ws, space.get()).size() != 1) ws.fail("a dimension scale must be one-dimensional");
  ws.ok(H5DSset_scale(scale.get(), name.c_str()), "cannot make dataset a dimension scale");
}

void H5File::flush() {
  ApiGuard guard;
  const Where w{path_, "/", {}};
  w.ok(H5Fflush(id_checked(w.obj), H5F_SCOPE_GLOBAL), "cannot flush file");
}

void H5File::copy_from(const H5File& src, const std::string& src_path,
                       const std::string& dst_path) {
  ApiGuard guard;
  const Where w{path_, normalize(dst_path, path_), {}};
  const Where ws{src.path_, normalize(src_path, src.path_), {}};
  const hid_t file = id_checked(w.obj);
  const hid_t src_file = src.id_checked(ws.obj);
  if (!object_exists(src_file, ws.obj)) ws.fail("source object not found");
  if (w.obj == "/") w.fail("cannot copy onto the root group");
  if (object_exists(file, w.obj)) w.fail("object already exists");
  H5Eclear2(H5E_DEFAULT);

  const std::vector<std::string> datasets = datasets_under(src_file, ws);
  const std::vector<ScaleLink> links = scale_links(src_file, datasets);
  PropList lcpl = link_props(w);
  w.ok(H5Ocopy(src_file, ws.obj.c_str(), file, w.obj.c_str(), H5P_DEFAULT, lcpl.get()),
       "cannot copy '" + ws.obj + "' from '" + src.path_ + "'");
  // A copy whose scales cannot be rebuilt is removed rather than left half-broken.
  try {
    rebuild_scales(file, w, ws.obj, datasets, links, same_file(src_file, file));
  } catch (...) {
    H5Ldelete(file, w.obj.c_str(), H5P_DEFAULT);
    throw;
  }
}

// ---------------------------------------------------------------------------------------------
// RowAppender

RowAppender::RowAppender(H5File& file, const std::string& path, std::size_t ncols,
                         const std::string& units, std::size_t chunk_rows)
    : file_path_(file.path()), ncols_(ncols), chunk_rows_(chunk_rows) {
  ApiGuard guard;
  path_ = normalize(path, file_path_);
  const Where w{file_path_, path_, {}};
  const hid_t fid = file.id_checked(path_);
  if (ncols == 0) w.fail("a table needs at least one column");
  if (chunk_rows == 0) w.fail("chunk_rows must be positive");
  // HDF5 limits a chunk to 2^32-1 elements and 4 GiB.
  constexpr std::size_t kMaxChunkElements = (std::size_t{1} << 32) / sizeof(double) - 1;
  if (chunk_rows > kMaxChunkElements / ncols) w.fail("chunk too large");

  const std::vector<hsize_t> dims{0, ncols};
  const std::vector<hsize_t> maxdims{H5S_UNLIMITED, ncols};
  const std::vector<hsize_t> chunk{chunk_rows, ncols};
  buffer_.resize(chunk_rows * ncols);
  // Rows arrive in order and a whole chunk is written at once, so no chunk is read back: without a chunk
  // cache (1 MiB per dataset by default, filled by every chunk written) the memory of a study's assembly
  // does not grow with its case count.
  PropList dapl(w.id(H5Pcreate(H5P_DATASET_ACCESS), "cannot create dataset access properties"));
  w.ok(H5Pset_chunk_cache(dapl.get(), H5D_CHUNK_CACHE_NSLOTS_DEFAULT, 0, H5D_CHUNK_CACHE_W0_DEFAULT),
       "cannot set the chunk cache");
  dset_ = create_dataset(fid, w, H5T_IEEE_F64LE, dims, maxdims, chunk, Storage::chunked_compressed, units, dapl.get()).release();
}

RowAppender::RowAppender(RowAppender&& other) noexcept
    : file_path_(std::move(other.file_path_)),
      path_(std::move(other.path_)),
      dset_(std::exchange(other.dset_, -1)),
      ncols_(other.ncols_),
      chunk_rows_(other.chunk_rows_),
      written_(other.written_),
      buffered_(std::exchange(other.buffered_, 0)),
      buffer_(std::move(other.buffer_)) {}

RowAppender& RowAppender::operator=(RowAppender&& other) noexcept {
  if (this != &other) {
    close();
    file_path_ = std::move(other.file_path_);
    path_ = std::move(other.path_);
    dset_ = std::exchange(other.dset_, -1);
    ncols_ = other.ncols_;
    chunk_rows_ = other.chunk_rows_;
    written_ = other.written_;
    buffered_ = std::exchange(other.buffered_, 0);
    buffer_ = std::move(other.buffer_);
  }
  return *this;
}

RowAppender::~RowAppender() { close(); }

void RowAppender::close() noexcept {
  if (dset_ < 0) return;
  try {
    flush();
  } catch (...) {
  }
  try {
    ApiGuard guard;
    H5Dclose(dset_);
  } catch (...) {
  }
  dset_ = -1;
}

void RowAppender::append(const double* row) {
  ApiGuard guard;
  const Where w{file_path_, path_, {}};
  if (dset_ < 0) w.fail("row appender is closed");
  if (row == nullptr) w.fail("null row");
  // A full buffer here means an earlier write failed: retry it before taking more rows.
  if (buffered_ == chunk_rows_) write_buffer();
  std::copy(row, row + ncols_, buffer_.begin() + static_cast<std::ptrdiff_t>(buffered_ * ncols_));
  ++buffered_;
  if (buffered_ == chunk_rows_) write_buffer();
}

void RowAppender::write_buffer() {
  const Where w{file_path_, path_, {}};
  const hsize_t total[2] = {written_ + buffered_, ncols_};
  w.ok(H5Dset_extent(dset_, total), "cannot extend table");
  Space file_space(w.id(H5Dget_space(dset_), "cannot read dataspace"));
  const hsize_t start[2] = {written_, 0};
  const hsize_t count[2] = {buffered_, ncols_};
  w.ok(H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start, nullptr, count, nullptr),
       "cannot select rows");
  Space mem_space(w.id(H5Screate_simple(2, count, nullptr), "cannot create dataspace"));
  w.ok(H5Dwrite(dset_, H5T_NATIVE_DOUBLE, mem_space.get(), file_space.get(), H5P_DEFAULT,
                buffer_.data()),
       "cannot write rows");
  written_ += buffered_;
  buffered_ = 0;
}

void RowAppender::flush() {
  ApiGuard guard;
  const Where w{file_path_, path_, {}};
  if (dset_ < 0) w.fail("row appender is closed");
  if (buffered_ > 0) write_buffer();
  w.ok(H5Fflush(dset_, H5F_SCOPE_LOCAL), "cannot flush file");
}

std::size_t RowAppender::rows() const { return written_ + buffered_; }

// ---------------------------------------------------------------------------------------------
// Column names

void set_column_names(H5File& file, const std::string& dataset_path,
                      const std::vector<std::string>& names, const std::vector<std::string>& units) {
  ApiGuard guard;
  const Where w{file.path(), normalize(dataset_path, file.path()), {}};
  if (names.size() != units.size()) {
    w.fail(std::to_string(names.size()) + " column names but " + std::to_string(units.size()) +
           " units");
  }
  const std::vector<std::size_t> dims = file.shape(w.obj);
  if (dims.empty() || dims.back() != names.size()) {
    w.fail(std::to_string(names.size()) + " column names do not match the last dimension");
  }
  std::set<std::string> seen;
  for (const std::string& n : names) {
    if (n.empty()) w.fail("empty column name");
    if (!seen.insert(n).second) w.fail("duplicate column name '" + n + "'");
  }
  for (const std::string& u : units) require_units(w, u);
  file.set_attr_strings(w.obj, "columns", names);
  file.set_attr_strings(w.obj, "column_units", units);
}

}  // namespace towsim::io
