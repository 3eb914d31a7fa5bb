// Tests for towsim::io::H5File, RowAppender and set_column_names (HDF5 output/input layer).
#include <catch2/catch.hpp>

#include <hdf5.h>
#include <hdf5_hl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <functional>
#include <fstream>
#include <iterator>
#include <filesystem>
#include <memory>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "towsim/io/h5_file.hpp"

namespace fs = std::filesystem;
using towsim::io::H5File;
using towsim::io::RowAppender;

namespace {

// A unique file name in the system temp directory, removed when the test ends.
class TempFile {
 public:
  explicit TempFile(const std::string& tag) {
    static std::atomic<unsigned> counter{0};
    std::random_device rd;
    path_ = (fs::temp_directory_path() /
             ("towsim_h5_" + tag + "_" + std::to_string(::getpid()) + "_" +
              std::to_string(counter++) + "_" + std::to_string(rd()) + ".h5"))
                .string();
  }
  ~TempFile() {
    std::error_code ec;
    fs::remove(path_, ec);
  }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// Number of HDF5 objects (files, groups, datasets, attributes, named types) still open anywhere.
ssize_t open_hdf5_objects() { return H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_ALL); }

// Collects the paths of all datasets in a file.
std::vector<std::string> dataset_paths(const std::string& file_path) {
  std::vector<std::string> out;
  hid_t file = H5Fopen(file_path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  REQUIRE(file >= 0);
  auto visit = [](hid_t, const char* name, const H5O_info_t* info, void* data) -> herr_t {
    if (info->type == H5O_TYPE_DATASET) {
      static_cast<std::vector<std::string>*>(data)->push_back(std::string("/") + name);
    }
    return 0;
  };
  REQUIRE(H5Ovisit(file, H5_INDEX_NAME, H5_ITER_NATIVE, visit, &out) >= 0);
  H5Fclose(file);
  return out;
}

// Number of filters and the first chunk dimension of a dataset (0 if contiguous).
std::pair<int, hsize_t> filters_and_chunk(const std::string& file_path, const std::string& ds) {
  hid_t file = H5Fopen(file_path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  hid_t dset = H5Dopen2(file, ds.c_str(), H5P_DEFAULT);
  hid_t dcpl = H5Dget_create_plist(dset);
  const int nfilters = H5Pget_nfilters(dcpl);
  hsize_t chunk[8] = {};
  if (H5Pget_layout(dcpl) == H5D_CHUNKED) H5Pget_chunk(dcpl, 8, chunk);
  H5Pclose(dcpl);
  H5Dclose(dset);
  H5Fclose(file);
  return {nfilters, chunk[0]};
}

}  // namespace

TEST_CASE("H5File round-trips doubles, ints and strings with dims", "[h5]") {
  TempFile tmp("roundtrip");
  std::vector<double> grid(3 * 4);
  for (std::size_t i = 0; i < grid.size(); ++i) grid[i] = 0.5 * static_cast<double>(i) - 1.25;
  std::vector<long long> ids{-4, 0, 7, 1LL << 40, -(1LL << 50), 9};
  std::vector<double> big(50 * 40);
  for (std::size_t i = 0; i < big.size(); ++i) big[i] = std::sin(0.01 * static_cast<double>(i));
  const std::vector<std::string> names{"tow", "cable", "", "Größe µ"};
  {
    H5File f = H5File::create(tmp.path());
    f.write("/results/grid", grid, {3, 4}, "m");
    f.write("/results/ids", ids, {2, 3}, "1");
    f.write("/results/big", big, {50, 40}, "N");
    f.write("scalar", std::vector<double>{42.0}, {}, "s");
    f.write("/empty", std::vector<double>{}, {0, 3}, "m");
    f.write_strings("/meta/names", names);
    CHECK_THROWS_AS(f.write("/bad", grid, {5, 4}, "m"), std::runtime_error);
    CHECK_THROWS_AS(f.write("/results/grid", grid, {3, 4}, "m"), std::runtime_error);
    CHECK_FALSE(f.exists("/bad"));
  }
  H5File f = H5File::open_read(tmp.path());
  std::vector<std::size_t> dims;
  CHECK(f.read_doubles("/results/grid", &dims) == grid);
  CHECK(dims == std::vector<std::size_t>{3, 4});
  CHECK(f.read_ints("/results/ids", &dims) == ids);
  CHECK(dims == std::vector<std::size_t>{2, 3});
  CHECK(f.read_doubles("/results/big", &dims) == big);
  CHECK(dims == std::vector<std::size_t>{50, 40});
  CHECK(f.read_doubles("/scalar", &dims) == std::vector<double>{42.0});
  CHECK(dims.empty());
  CHECK(f.read_doubles("/empty", &dims).empty());
  CHECK(dims == std::vector<std::size_t>{0, 3});
  CHECK(f.read_strings("/meta/names") == names);
  CHECK(f.shape("/meta/names") == std::vector<std::size_t>{4});
  // Integers widen to doubles; doubles are not silently truncated to integers.
  CHECK(f.read_doubles("/results/ids")[2] == 7.0);
  CHECK_THROWS_AS(f.read_ints("/results/grid"), std::runtime_error);
  CHECK_THROWS_AS(f.read_strings("/results/grid"), std::runtime_error);
  // Numbers are chunked at any size with shuffle, gzip and a Fletcher-32 checksum per chunk; a few strings
  // are contiguous (no filter takes a checksum of them).
  CHECK(filters_and_chunk(tmp.path(), "/results/grid") == std::pair<int, hsize_t>{3, 3});
  const auto [nfilters, chunk0] = filters_and_chunk(tmp.path(), "/results/big");
  CHECK(nfilters == 3);
  CHECK(chunk0 > 0);
  CHECK(filters_and_chunk(tmp.path(), "/meta/names") == std::pair<int, hsize_t>{0, 0});
}

namespace {

std::vector<unsigned char> bytes_of(const std::string& path) {
  std::ifstream is(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(is), std::istreambuf_iterator<char>()};
}

void write_bytes(const std::string& path, const std::vector<unsigned char>& b) {
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
}

}  // namespace

namespace {

// Runs `f` in a child process and returns what it returns. The child ends with _exit, past LeakSanitizer:
// HDF5 1.10.8 does not free an object header whose checksum failed (H5O_protect), a leak of the library's
// that thousands of damaged reads would report (the asan-fast preset runs these tests).
std::string in_child(const std::function<std::string()>& f) {
  int fd[2];
  REQUIRE(::pipe(fd) == 0);
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    ::close(fd[0]);
    std::string out;
    try {
      out = f();
    } catch (const std::exception& e) {
      out = std::string("child failed: ") + e.what();
    }
    std::size_t done = 0;
    while (done < out.size()) {
      const ssize_t n = ::write(fd[1], out.data() + done, out.size() - done);
      if (n <= 0) break;
      done += static_cast<std::size_t>(n);
    }
    ::_exit(0);
  }
  ::close(fd[1]);
  std::string out;
  char buf[4096];
  for (ssize_t n; (n = ::read(fd[0], buf, sizeof buf)) > 0;) out.append(buf, static_cast<std::size_t>(n));
  ::close(fd[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  CHECK(WIFEXITED(status));
  return out;
}

}  // namespace

TEST_CASE("H5File's files carry checksums: a damaged value or attribute is refused, not read as another", "[h5]") {
  // One bit flipped in a dataset's stored chunk, or in an object header, was read back as other numbers
  // or other text (the HDF5 1.0 format has no checksums). Written through the in-memory image (commit),
  // whose superblock checksum HDF5 1.10 leaves stale: the file must reopen.
  TempFile tmp("checksums");
  const std::vector<double> values = {1.5, 2.5, 3.5, 4.5};
  const std::string marker = "a-unique-long-name-marker";
  {
    H5File f = H5File::create_in_memory(tmp.path());
    f.write("/x", values, {4}, "m");
    f.set_attr("/x", "long_name", marker);
    f.commit(tmp.path());
  }
  {
    H5File f = H5File::open_read(tmp.path());
    REQUIRE(f.read_doubles("/x") == values);
    REQUIRE(f.attr_string("/x", "long_name") == marker);
  }
  const std::vector<unsigned char> good = bytes_of(tmp.path());
  // The chunk: its address from the library.
  haddr_t addr = HADDR_UNDEF;
  hsize_t size = 0;
  {
    hid_t file = H5Fopen(tmp.path().c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    hid_t dset = H5Dopen2(file, "/x", H5P_DEFAULT);
    hid_t space = H5Dget_space(dset);
    hsize_t offset[1] = {0};
    unsigned mask = 0;
    const herr_t rc = H5Dget_chunk_info(dset, space, 0, offset, &mask, &addr, &size);
    H5Sclose(space);
    H5Dclose(dset);
    H5Fclose(file);
    REQUIRE(rc >= 0);
  }
  REQUIRE(addr != HADDR_UNDEF);
  REQUIRE(size > 4);
  // Every byte but the global heap's (where HDF5 keeps variable-length text, without a checksum): a flipped
  // bit is refused, or changes nothing that is read back. The first format (HDF5 1.0) read 1 in 300 such
  // flips of a study file as other values. The chunk's own bytes must all be refused.
  std::size_t gcol_begin = good.size(), gcol_end = good.size();
  const std::string gcol = "GCOL";
  if (const auto g = std::search(good.begin(), good.end(), gcol.begin(), gcol.end()); g != good.end()) {
    gcol_begin = static_cast<std::size_t>(g - good.begin());
    std::uint64_t len = 0;
    for (int j = 7; j >= 0; --j) len = (len << 8) | good[gcol_begin + 8 + static_cast<std::size_t>(j)];
    gcol_end = gcol_begin + len;
  }
  const std::string report = in_child([&] {
    std::size_t refused = 0, same = 0;
    std::string wrong;  // the bytes whose flip read as something else, or whose chunk flip was not refused
    for (std::size_t k = 0; k < good.size(); ++k) {
      if (k >= gcol_begin && k < gcol_end) continue;
      std::vector<unsigned char> bad = good;
      bad[k] ^= static_cast<unsigned char>(1u << (k % 8));
      write_bytes(tmp.path(), bad);
      try {
        H5File f = H5File::open_read(tmp.path());
        const bool equal = f.read_doubles("/x") == values && f.attr_string("/x", "long_name") == marker &&
                           f.attr_string("/x", "units") == "m";
        if (!equal || (k >= addr && k < addr + size)) wrong += " " + std::to_string(k);
        ++same;
      } catch (const std::exception&) {
        ++refused;
      }
    }
    return "refused " + std::to_string(refused) + " same " + std::to_string(same) + " wrong" + wrong;
  });
  INFO(report << " (of " << good.size() << " bytes; chunk at " << addr << ", " << size << " bytes)");
  std::size_t refused = 0, same = 0;
  REQUIRE(std::sscanf(report.c_str(), "refused %zu same %zu", &refused, &same) == 2);
  CHECK(report.substr(report.find("wrong")) == "wrong");
  CHECK(refused > 100);
  CHECK(refused + same == good.size() - (gcol_end - std::min(gcol_begin, gcol_end)));
  CHECK(open_hdf5_objects() == 0);
}

TEST_CASE("H5File puts a units attribute on every numeric dataset, none on strings", "[h5]") {
  TempFile tmp("units");
  {
    H5File f = H5File::create(tmp.path());
    f.write("/a/x", std::vector<double>{1, 2, 3}, {3}, "m/s");
    f.write("/a/n", std::vector<long long>{1, 2}, {2}, "1");
    f.write_strings("/b/labels", {"p", "q"});
    RowAppender table(f, "/c/history", 2, "kN", 8);
    const double row[2] = {1.0, 2.0};
    table.append(row);
    CHECK_THROWS_AS(f.write("/a/y", std::vector<double>{1}, {1}, ""), std::runtime_error);
    CHECK_THROWS_AS(RowAppender(f, "/c/bad", 2, ""), std::runtime_error);
    CHECK_FALSE(f.exists("/a/y"));
    CHECK(f.attr_string("/a/x", "units") == "m/s");
    f.write_string("/b/text", "one text");
  }
  const std::vector<std::string> paths = dataset_paths(tmp.path());
  CHECK(paths.size() == 5);
  H5File f = H5File::open_read(tmp.path());
  // Numbers carry units; strings carry none (CF: units are for quantities).
  for (const std::string& p : paths) {
    INFO(p);
    if (p.rfind("/b/", 0) == 0)
      CHECK_THROWS_WITH(f.attr_string(p, "units"), Catch::Contains("attribute not found"));
    else
      CHECK_FALSE(f.attr_string(p, "units").empty());
  }
  CHECK(f.read_strings("/b/text") == std::vector<std::string>{"one text"});
  CHECK(f.shape("/b/text").empty());
  CHECK(f.attr_string("/c/history", "units") == "kN");
}

TEST_CASE("H5File attributes round-trip and are replaced", "[h5]") {
  TempFile tmp("attrs");
  {
    H5File f = H5File::create(tmp.path());
    f.create_group("/run");
    f.write("/run/t", std::vector<double>{0, 1}, {2}, "s");
    f.set_attr("/", "program", "towsim");
    f.set_attr("/", "version", std::string("0.1.0 ✓"));
    f.set_attr("/run", "dt", 0.025);
    f.set_attr("/run", "steps", 123456789012LL);
    f.set_attr("/run", "seed", 17);
    f.set_attr("/run/t", "long_name", "time");
    f.set_attr("/run", "dt", 0.05);
    f.set_attr("/run", "steps", "replaced by a string");
    f.set_attr_strings("/run", "tags", {"a", "bé", ""});
    CHECK_THROWS_AS(f.set_attr("/run", "bad", std::string("\xff\xfe")), std::runtime_error);
    CHECK_THROWS_AS(f.set_attr("/missing", "x", 1.0), std::runtime_error);
  }
  H5File f = H5File::open_read(tmp.path());
  CHECK(f.attr_string("/", "program") == "towsim");
  CHECK(f.attr_string("/", "version") == "0.1.0 ✓");
  CHECK(f.attr_double("/run", "dt") == 0.05);
  CHECK(f.attr_int("/run", "seed") == 17);
  CHECK(f.attr_double("/run", "seed") == 17.0);
  CHECK(f.attr_string("/run", "steps") == "replaced by a string");
  CHECK(f.attr_string("/run/t", "long_name") == "time");
  CHECK(f.attr_strings("/run", "tags") == std::vector<std::string>{"a", "bé", ""});
  CHECK_THROWS_AS(f.attr_double("/run", "steps"), std::runtime_error);
  CHECK_THROWS_AS(f.attr_string("/run", "dt"), std::runtime_error);
  CHECK_THROWS_WITH(f.attr_double("/run", "nope"), Catch::Contains("nope") &&
                                                       Catch::Contains(tmp.path()));
}

TEST_CASE("H5File creates nested groups and finds objects at any depth", "[h5]") {
  TempFile tmp("groups");
  H5File f = H5File::create(tmp.path());
  f.create_group("/a/b/c/d");
  f.create_group("/a/b/c/d");
  f.create_group("a/b/e/");
  f.write("/a/b/c/d/x", std::vector<double>{1}, {1}, "1");
  CHECK(f.exists("/"));
  CHECK(f.exists("/a"));
  CHECK(f.exists("/a/b/c"));
  CHECK(f.exists("/a/b/c/d"));
  CHECK(f.exists("/a/b/e"));
  CHECK(f.exists("/a/b/c/d/x"));
  CHECK_FALSE(f.exists("/a/b/c/d/y"));
  CHECK_FALSE(f.exists("/nope/deeper/still"));
  CHECK_FALSE(f.exists("/a/b/c/d/x/under_a_dataset"));
  CHECK_THROWS_AS(f.create_group("/a/b/c/d/x"), std::runtime_error);
}

TEST_CASE("RowAppender writes 1000 rows in chunks of 64 and reads back after reopening", "[h5]") {
  TempFile tmp("rows");
  constexpr std::size_t kRows = 1000;
  constexpr std::size_t kCols = 3;
  std::vector<double> expected;
  {
    H5File f = H5File::create(tmp.path());
    RowAppender table(f, "/history/state", kCols, "m", 64);
    for (std::size_t i = 0; i < kRows; ++i) {
      const double row[kCols] = {0.1 * static_cast<double>(i), -static_cast<double>(i),
                                 static_cast<double>(i * i)};
      table.append(row);
      expected.insert(expected.end(), row, row + kCols);
    }
    CHECK(table.rows() == kRows);
    // 1000 = 15 * 64 + 40: the last 40 rows are still buffered until flush().
    CHECK(f.shape("/history/state") == std::vector<std::size_t>{960, kCols});
    table.flush();
    CHECK(table.rows() == kRows);
    CHECK(f.shape("/history/state") == std::vector<std::size_t>{kRows, kCols});
    // A second read-only handle in the same process sees the flushed rows.
    H5File reader = H5File::open_read(tmp.path());
    CHECK(reader.read_doubles("/history/state") == expected);
  }
  CHECK(open_hdf5_objects() == 0);
  H5File f = H5File::open_read(tmp.path());
  std::vector<std::size_t> dims;
  CHECK(f.read_doubles("/history/state", &dims) == expected);
  CHECK(dims == std::vector<std::size_t>{kRows, kCols});
  const auto [nfilters, chunk0] = filters_and_chunk(tmp.path(), "/history/state");
  CHECK(nfilters == 3);
  CHECK(chunk0 == 64);
}

TEST_CASE("RowAppender flushes on destruction", "[h5]") {
  TempFile tmp("rows_dtor");
  {
    H5File f = H5File::create(tmp.path());
    RowAppender table(f, "/h", 2, "1", 16);
    for (int i = 0; i < 5; ++i) {
      const double row[2] = {static_cast<double>(i), 2.0 * i};
      table.append(row);
    }
    RowAppender moved = std::move(table);
    CHECK(moved.rows() == 5);
  }
  H5File f = H5File::open_read(tmp.path());
  CHECK(f.read_doubles("/h") == std::vector<double>{0, 0, 1, 2, 2, 4, 3, 6, 4, 8});
}

TEST_CASE("attach_scale attaches a dimension scale", "[h5]") {
  TempFile tmp("scales");
  {
    H5File f = H5File::create(tmp.path());
    f.write("/t", std::vector<double>{0, 1, 2}, {3}, "s");
    f.write("/x", std::vector<double>{0, 1, 2, 3, 4, 5}, {3, 2}, "m");
    f.attach_scale("/x", 0, "/t", "time");
    f.attach_scale("/x", 0, "/t", "time");
    CHECK_THROWS_AS(f.attach_scale("/x", 1, "/t", "time"), std::runtime_error);
    CHECK_THROWS_AS(f.attach_scale("/x", 2, "/t", "time"), std::runtime_error);
    CHECK_THROWS_AS(f.attach_scale("/x", 0, "/missing", "time"), std::runtime_error);
    // The HL library writes NAME and CLASS as fixed-length strings; they read back too.
    CHECK(f.attr_string("/t", "NAME") == "time");
    CHECK(f.attr_string("/t", "CLASS") == "DIMENSION_SCALE");
  }
  hid_t file = H5Fopen(tmp.path().c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  hid_t x = H5Dopen2(file, "/x", H5P_DEFAULT);
  hid_t t = H5Dopen2(file, "/t", H5P_DEFAULT);
  CHECK(H5DSis_scale(t) > 0);
  CHECK(H5DSis_attached(x, t, 0) > 0);
  CHECK(H5DSget_num_scales(x, 0) == 1);
  CHECK(H5DSget_num_scales(x, 1) == 0);
  // netCDF-4 style: the scale names the dimension; no DIMENSION_LABELS attribute leaks to readers.
  CHECK(H5Aexists(x, "DIMENSION_LABELS") == 0);
  H5Dclose(t);
  H5Dclose(x);
  H5Fclose(file);
}

TEST_CASE("H5File errors name the file and object", "[h5]") {
  const std::string missing =
      (fs::temp_directory_path() / "towsim_h5_definitely_missing_dir" / "nothing.h5").string();
  CHECK_THROWS_WITH(H5File::open_read(missing), Catch::Contains(missing));
  CHECK_THROWS_WITH(H5File::open_rw(missing), Catch::Contains(missing));
  CHECK_THROWS_AS(H5File::open_read(missing), std::runtime_error);

  TempFile tmp("errors");
  H5File f = H5File::create(tmp.path());
  CHECK_THROWS_WITH(f.read_doubles("/no/such/data"),
                    Catch::Contains(tmp.path()) && Catch::Contains("/no/such/data"));
  H5File moved = std::move(f);
  CHECK_THROWS_WITH(f.exists("/"), Catch::Contains("not open"));
  CHECK(moved.exists("/"));
}

TEST_CASE("copy_from copies a group with datasets, attributes and scales", "[h5]") {
  TempFile src_tmp("copy_src");
  TempFile dst_tmp("copy_dst");
  H5File src = H5File::create(src_tmp.path());
  src.write("/case1/t", std::vector<double>{0, 0.5, 1}, {3}, "s");
  src.write("/case1/sub/f", std::vector<double>{1, 2, 3, 4, 5, 6}, {3, 2}, "N");
  src.write("/case1/n", std::vector<long long>{5, 6}, {2}, "1");
  src.set_attr("/case1", "speed", 2.5);
  src.set_attr("/case1/sub/f", "long_name", "tension");
  src.attach_scale("/case1/sub/f", 0, "/case1/t", "time");
  {
    H5File dst = H5File::create(dst_tmp.path());
    dst.copy_from(src, "/case1", "/studies/run_007");
    CHECK_THROWS_AS(dst.copy_from(src, "/case1", "/studies/run_007"), std::runtime_error);
    CHECK_THROWS_AS(dst.copy_from(src, "/nope", "/x"), std::runtime_error);
    src.copy_from(src, "/case1/n", "/copy_of_n");
  }
  CHECK(src.read_ints("/copy_of_n") == std::vector<long long>{5, 6});

  H5File dst = H5File::open_read(dst_tmp.path());
  std::vector<std::size_t> dims;
  CHECK(dst.read_doubles("/studies/run_007/sub/f", &dims) ==
        std::vector<double>{1, 2, 3, 4, 5, 6});
  CHECK(dims == std::vector<std::size_t>{3, 2});
  CHECK(dst.read_ints("/studies/run_007/n") == std::vector<long long>{5, 6});
  CHECK(dst.attr_double("/studies/run_007", "speed") == 2.5);
  CHECK(dst.attr_string("/studies/run_007/sub/f", "long_name") == "tension");
  CHECK(dst.attr_string("/studies/run_007/sub/f", "units") == "N");

  hid_t file = H5Fopen(dst_tmp.path().c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  hid_t f = H5Dopen2(file, "/studies/run_007/sub/f", H5P_DEFAULT);
  hid_t t = H5Dopen2(file, "/studies/run_007/t", H5P_DEFAULT);
  CHECK(H5DSis_attached(f, t, 0) > 0);
  CHECK(H5DSget_num_scales(f, 0) == 1);
  H5Dclose(t);
  H5Dclose(f);
  H5Fclose(file);

  // Within one file the copy gets its own scale and the original keeps its attachment.
  src.copy_from(src, "/case1", "/case1_copy");
  hid_t sf = H5Fopen(src_tmp.path().c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  hid_t f0 = H5Dopen2(sf, "/case1/sub/f", H5P_DEFAULT);
  hid_t t0 = H5Dopen2(sf, "/case1/t", H5P_DEFAULT);
  hid_t f1 = H5Dopen2(sf, "/case1_copy/sub/f", H5P_DEFAULT);
  hid_t t1 = H5Dopen2(sf, "/case1_copy/t", H5P_DEFAULT);
  CHECK(H5DSis_attached(f0, t0, 0) > 0);
  CHECK(H5DSis_attached(f1, t1, 0) > 0);
  CHECK(H5DSis_attached(f1, t0, 0) == 0);
  CHECK(H5DSget_num_scales(f1, 0) == 1);
  for (hid_t id : {f0, t0, f1, t1}) H5Dclose(id);
  H5Fclose(sf);
}

TEST_CASE("set_column_names stores columns and column_units", "[h5]") {
  TempFile tmp("columns");
  H5File f = H5File::create(tmp.path());
  {
    RowAppender table(f, "/history", 3, "mixed", 4);
    const double row[3] = {0.0, 1.0, 2.0};
    table.append(row);
  }
  towsim::io::set_column_names(f, "/history", {"t", "x", "tension"}, {"s", "m", "N"});
  CHECK(f.attr_strings("/history", "columns") == std::vector<std::string>{"t", "x", "tension"});
  CHECK(f.attr_strings("/history", "column_units") == std::vector<std::string>{"s", "m", "N"});
  CHECK_THROWS_AS(towsim::io::set_column_names(f, "/history", {"t", "x"}, {"s", "m"}),
                  std::runtime_error);
  CHECK_THROWS_AS(towsim::io::set_column_names(f, "/history", {"t", "t", "x"}, {"s", "s", "m"}),
                  std::runtime_error);
  CHECK_THROWS_AS(towsim::io::set_column_names(f, "/history", {"t", "x", "y"}, {"s", "", "m"}),
                  std::runtime_error);
}

TEST_CASE("H5File leaves no HDF5 handles open, also after errors", "[h5]") {
  TempFile tmp("leaks");
  REQUIRE(open_hdf5_objects() == 0);
  {
    H5File f = H5File::create(tmp.path());
    f.write("/a/x", std::vector<double>(2000, 1.0), {2000}, "m");
    f.write("/a/t", std::vector<double>(2000, 2.0), {2000}, "s");
    f.write_strings("/a/s", {"x", "y"});
    f.set_attr("/a", "k", 1.0);
    f.set_attr_strings("/a/x", "tags", {"u", "v"});
    f.attach_scale("/a/x", 0, "/a/t", "time");
    CHECK(f.read_strings("/a/s").size() == 2);
    CHECK(f.attr_strings("/a/x", "tags").size() == 2);
    CHECK_THROWS(f.attach_scale("/a/x", 0, "/a/missing", "nope"));
    CHECK_THROWS(f.read_ints("/a/x"));
    CHECK_THROWS(f.attr_string("/a", "k"));
    CHECK_THROWS(f.write("/a/x", std::vector<double>{1}, {1}, "m"));
    f.flush();
  }
  CHECK(open_hdf5_objects() == 0);
  CHECK_THROWS(H5File::open_read(tmp.path() + ".missing"));
  CHECK(open_hdf5_objects() == 0);
}

TEST_CASE("H5File and RowAppender can be used from several threads at once", "[h5]") {
  constexpr int kThreads = 4;
  constexpr std::size_t kRows = 300;
  std::vector<std::unique_ptr<TempFile>> files;
  for (int i = 0; i < kThreads; ++i) files.push_back(std::make_unique<TempFile>("threads"));
  std::atomic<int> failures{0};
  std::vector<std::thread> threads;
  for (int i = 0; i < kThreads; ++i) {
    threads.emplace_back([&, i] {
      try {
        H5File f = H5File::create(files[i]->path());
        f.set_attr("/", "case", i);
        RowAppender table(f, "/h", 2, "m", 32);
        for (std::size_t r = 0; r < kRows; ++r) {
          const double row[2] = {static_cast<double>(i), static_cast<double>(r)};
          table.append(row);
        }
        table.flush();
        f.write("/x", std::vector<double>(1500, static_cast<double>(i)), {1500}, "m");
      } catch (...) {
        ++failures;
      }
    });
  }
  for (std::thread& t : threads) t.join();
  REQUIRE(failures == 0);
  for (int i = 0; i < kThreads; ++i) {
    H5File f = H5File::open_read(files[i]->path());
    CHECK(f.attr_int("/", "case") == i);
    const std::vector<double> h = f.read_doubles("/h");
    REQUIRE(h.size() == 2 * kRows);
    CHECK(h[0] == static_cast<double>(i));
    CHECK(h[2 * kRows - 1] == static_cast<double>(kRows - 1));
    CHECK(f.read_doubles("/x") == std::vector<double>(1500, static_cast<double>(i)));
  }
}

TEST_CASE("write_uncompressed stores a large dataset uncompressed, under a checksum", "[h5]") {
  const TempFile tmp("uncompressed");
  const std::string& path = tmp.path();
  std::vector<double> v(5000);
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = 0.5 * static_cast<double>(i);
  {
    auto f = towsim::io::H5File::create(path);
    f.write_uncompressed("/a", v, {50, 100}, "m");
  }
  const auto f = towsim::io::H5File::open_read(path);
  std::vector<std::size_t> dims;
  CHECK(f.read_doubles("/a", &dims) == v);
  CHECK(dims == std::vector<std::size_t>{50, 100});
  CHECK(f.attr_string("/a", "units") == "m");
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  const hid_t d = H5Dopen2(file, "/a", H5P_DEFAULT);
  const hid_t plist = H5Dget_create_plist(d);
  // Chunked, with Fletcher-32 alone: a case file's history, copied into the study file on --resume, was
  // unchecked and a flipped bit went into the study without a word.
  CHECK(H5Pget_layout(plist) == H5D_CHUNKED);
  REQUIRE(H5Pget_nfilters(plist) == 1);
  unsigned flags = 0;
  std::size_t nelmts = 0;
  CHECK(H5Pget_filter2(plist, 0, &flags, &nelmts, nullptr, 0, nullptr, nullptr) == H5Z_FILTER_FLETCHER32);
  H5Pclose(plist);
  H5Dclose(d);
  H5Fclose(file);
}

TEST_CASE("a scalar dataset is kept in its object header, under the header's checksum", "[h5]") {
  // A run file's /summary values are scalars, which cannot be chunked: a flipped byte read as another value.
  const TempFile tmp("scalar");
  {
    auto f = towsim::io::H5File::create(tmp.path());
    f.write("/s", std::vector<double>{12626.33}, {}, "N");
  }
  const hid_t file = H5Fopen(tmp.path().c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  const hid_t d = H5Dopen2(file, "/s", H5P_DEFAULT);
  const hid_t plist = H5Dget_create_plist(d);
  CHECK(H5Pget_layout(plist) == H5D_COMPACT);
  H5Pclose(plist);
  H5Dclose(d);
  H5Fclose(file);
  // The value's bytes, found in the file: each flipped bit is refused (read in a child, see in_child).
  const std::vector<unsigned char> good = bytes_of(tmp.path());
  const double v = 12626.33;
  const auto* vb = reinterpret_cast<const unsigned char*>(&v);
  const auto at = std::search(good.begin(), good.end(), vb, vb + sizeof v);
  REQUIRE(at != good.end());
  const std::string report = in_child([&] {
    std::string read;  // the bytes whose flip was read
    for (std::size_t k = 0; k < sizeof v; ++k) {
      std::vector<unsigned char> bad = good;
      bad[static_cast<std::size_t>(at - good.begin()) + k] ^= 0x04;
      write_bytes(tmp.path(), bad);
      try {
        (void)H5File::open_read(tmp.path()).read_doubles("/s");
        read += " " + std::to_string(k);
      } catch (const std::exception&) {
      }
    }
    return "read" + read;
  });
  CHECK(report == "read");
  CHECK(open_hdf5_objects() == 0);
}
