// HDF5 output/input for towsim: an RAII file handle with groups, attributes, whole datasets
// (doubles and 64-bit integers that always carry a "units" attribute, UTF-8 strings that carry
// none), dimension scales (netCDF-4 style: no dimension labels) and object copies, plus RowAppender for growing time-history tables. Built on the HDF5
// C API; every failure is reported as std::runtime_error naming the file and the object path.
// All calls are serialised by one library-wide mutex, so files may be used from several threads.
#pragma once

#include <concepts>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace towsim::io {

class RowAppender;

// A write to disk that failed (disk full, file size limit, I/O error, permission): the one error class
// the command line maps to its "output could not be written" exit code. The message names the file.
class WriteError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Writes `bytes` to `path` (created or truncated) with every write() and close() checked; on failure
// the partial file is removed and WriteError names the file and the system's reason.
void write_file_checked(const std::string& path, const void* bytes, std::size_t size);

/// Creates the folders above an output file `path` (none for a bare file name), or WriteError naming the
/// folder that cannot be made.
void make_parent_folder(const std::string& path);

/// What is wrong with `path` as the name of an output file, or "" if nothing: empty, a folder, or an
/// existing device, FIFO or socket, which the finished file would replace (outputs are renamed into place).
std::string output_file_problem(const std::string& path);

// An open HDF5 file. Object paths are absolute ("/a/b"); a missing leading '/' is accepted and
// means the same, and "/" is the root group. Closing is weak: objects still open elsewhere (such
// as a live RowAppender) keep the underlying file open until they are closed too.
class H5File {
 public:
  static H5File create(const std::string& path);
  static H5File open_read(const std::string& path);
  static H5File open_rw(const std::string& path);
  // A file built in memory (HDF5 core driver, no backing store): HDF5 itself never writes to disk, so
  // a full disk cannot leave the library in a half-flushed state. commit() writes the finished image.
  static H5File create_in_memory(const std::string& path);
  // In-memory files only: writes the complete file image to `path` through write_file_checked() and
  // closes this file. Throws WriteError (disk) or std::runtime_error (HDF5) and leaves no file behind.
  void commit(const std::string& path);
  // Closes the file and reports a failed close (the final flush of a disk file) as WriteError, which
  // the destructor cannot. Afterwards the object is empty.
  void close_checked();

  H5File(H5File&& other) noexcept;
  H5File& operator=(H5File&& other) noexcept;
  H5File(const H5File&) = delete;
  H5File& operator=(const H5File&) = delete;
  ~H5File();

  const std::string& path() const;

  // Groups: intermediate groups are created; an existing group is left alone.
  void create_group(const std::string& group_path);
  bool exists(const std::string& object_path) const;

  // Scalar attributes on any group or dataset; an attribute of the same name is replaced.
  // Strings are stored as variable-length UTF-8 and must be valid UTF-8 without NUL bytes.
  void set_attr(const std::string& obj, const std::string& name, const std::string& value);
  void set_attr(const std::string& obj, const std::string& name, double value);
  void set_attr(const std::string& obj, const std::string& name, long long value);
  // Other integer types are stored as 64-bit integers (bool is rejected at compile time).
  template <std::integral T>
    requires(!std::same_as<T, bool> && !std::same_as<T, long long>)
  void set_attr(const std::string& obj, const std::string& name, T value) {
    if (!std::in_range<long long>(value)) {
      throw std::runtime_error("towsim::io: integer attribute '" + name + "' on '" + obj + "' in '" +
                               path_ + "' does not fit in 64 bits");
    }
    set_attr(obj, name, static_cast<long long>(value));
  }
  // 1-D array of variable-length UTF-8 strings (h5py reads an array of str).
  void set_attr_strings(const std::string& obj, const std::string& name,
                        const std::vector<std::string>& values);

  bool has_attr(const std::string& obj, const std::string& name) const;
  std::string attr_string(const std::string& obj, const std::string& name) const;
  double attr_double(const std::string& obj, const std::string& name) const;
  long long attr_int(const std::string& obj, const std::string& name) const;
  std::vector<std::string> attr_strings(const std::string& obj, const std::string& name) const;

  // Whole datasets, row-major with shape `dims` (empty dims = scalar). Parent groups are created;
  // writing to a path that already exists throws. `units` must be non-empty ("1" = dimensionless).
  // String datasets (variable-length UTF-8) have no units attribute.
  // Datasets with more than 1024 elements are chunked with shuffle + gzip level 4.
  void write(const std::string& path, const std::vector<double>& data,
             const std::vector<std::size_t>& dims, const std::string& units);
  void write(const std::string& path, const std::vector<long long>& data,
             const std::vector<std::size_t>& dims, const std::string& units);
  // The same as write() for doubles, but never compressed (staging files; still chunked, under a checksum).
  void write_uncompressed(const std::string& path, const std::vector<double>& data,
                          const std::vector<std::size_t>& dims, const std::string& units);
  void write_strings(const std::string& path, const std::vector<std::string>& data);
  // A scalar string dataset (one text, e.g. a configuration file).
  void write_string(const std::string& path, const std::string& value);

  // Reads convert on the fly: read_doubles accepts integer or float datasets, read_ints integer
  // datasets only, read_strings fixed or variable-length string datasets. Data come back flattened.
  std::vector<double> read_doubles(const std::string& path,
                                   std::vector<std::size_t>* dims = nullptr) const;
  std::vector<long long> read_ints(const std::string& path,
                                   std::vector<std::size_t>* dims = nullptr) const;
  std::vector<std::string> read_strings(const std::string& path) const;
  std::vector<std::size_t> shape(const std::string& dataset_path) const;

  // Makes the 1-D dataset `scale_path` a dimension scale called `name` and attaches it to
  // dimension `dim` of `dataset_path`. The scale length must match the dimension. Attaching the
  // same scale twice is a no-op. No DIMENSION_LABELS are written: as in netCDF-4, a dimension is
  // named by its scale (netCDF readers take the scale dataset's name, so `name` should match it).
  void attach_scale(const std::string& dataset_path, unsigned dim, const std::string& scale_path,
                    const std::string& name);
  // Makes the 1-D dataset `scale_path` a dimension scale called `name` (a netCDF coordinate
  // variable) without attaching it to anything.
  void make_scale(const std::string& scale_path, const std::string& name);

  void flush();

  // Deep copy of a group or dataset with its attributes from `src` (which may be this file) to
  // `dst_path`, which must not exist yet. Dimension-scale attachments are rebuilt in the copy:
  // scales inside the copied subtree are attached as their copies; scales outside it stay
  // attached within the same file and are dropped across files.
  void copy_from(const H5File& src, const std::string& src_path, const std::string& dst_path);

 private:
  friend class RowAppender;
  H5File(std::string path, std::int64_t id);
  void write_doubles(const std::string& path, const std::vector<double>& data,
                     const std::vector<std::size_t>& dims, const std::string& units, bool compress);
  std::int64_t id_checked(const std::string& obj) const;
  void close() noexcept;

  std::string path_;
  std::int64_t id_ = -1;
  bool in_memory_ = false;
};

// A 2-D table [rows, ncols] of doubles that grows along rows (extendible, chunked, shuffle+gzip).
// Rows are buffered and written one chunk at a time; flush() writes a partial chunk and flushes
// the file. The appender keeps its dataset open, so destroy it before expecting the file closed.
class RowAppender {
 public:
  RowAppender(H5File& file, const std::string& path, std::size_t ncols, const std::string& units,
              std::size_t chunk_rows = 256);
  RowAppender(RowAppender&& other) noexcept;
  RowAppender& operator=(RowAppender&& other) noexcept;
  RowAppender(const RowAppender&) = delete;
  RowAppender& operator=(const RowAppender&) = delete;
  ~RowAppender();

  // Copies `ncols` values from `row`.
  void append(const double* row);
  void flush();
  std::size_t rows() const;
  std::size_t cols() const { return ncols_; }

 private:
  void write_buffer();
  void close() noexcept;

  std::string file_path_;
  std::string path_;
  std::int64_t dset_ = -1;
  std::size_t ncols_ = 0;
  std::size_t chunk_rows_ = 0;
  std::size_t written_ = 0;
  std::size_t buffered_ = 0;
  std::vector<double> buffer_;
};

// Stores the string array attributes "columns" and "column_units" on a dataset whose last
// dimension has one entry per name. Names must be non-empty and unique, units non-empty.
void set_column_names(H5File& file, const std::string& dataset_path,
                      const std::vector<std::string>& names, const std::vector<std::string>& units);

}  // namespace towsim::io
