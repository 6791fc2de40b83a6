// `steadyhand export --hdf5` through HDF5's C API (Debian's libhdf5). The file keeps to the 1.8
// format (H5F_LIBVER_V18), which every HDF5 since 2008 reads, MATLAB's included, and which stores
// many attributes densely, as the flattened header needs.
#include "hdf5_export.hpp"

#include "steadyhand/base/errors.hpp"
#include "steadyhand/base/file_io.hpp"

#include <hdf5.h>
#include <nlohmann/json.hpp>

#include <cerrno>
#include <utility>

namespace sh {

namespace {

using json = nlohmann::ordered_json;

// One HDF5 identifier, closed with its own function when it goes.
class Id {
 public:
  Id() = default;
  Id(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  ~Id() { reset(); }
  Id(Id&& o) noexcept : id_(std::exchange(o.id_, H5I_INVALID_HID)), close_(o.close_) {}
  Id& operator=(Id&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = std::exchange(o.id_, H5I_INVALID_HID);
      close_ = o.close_;
    }
    return *this;
  }
  Id(const Id&) = delete;
  Id& operator=(const Id&) = delete;
  hid_t get() const noexcept { return id_; }
  /// The identifier, no longer closed by this.
  hid_t release() noexcept { return std::exchange(id_, H5I_INVALID_HID); }
  void reset() noexcept {
    if (id_ >= 0 && close_) close_(id_);
    id_ = H5I_INVALID_HID;
  }

 private:
  hid_t id_ = H5I_INVALID_HID;
  herr_t (*close_)(hid_t) = nullptr;
};

// The file's type and the memory type of a column of `kind`.
std::pair<hid_t, hid_t> types_of(ExportKind kind) {
  switch (kind) {
    case ExportKind::Tick:
      return {H5T_STD_I64LE, H5T_NATIVE_INT64};
    case ExportKind::Flag:
    case ExportKind::Phase:
      return {H5T_STD_U8LE, H5T_NATIVE_UINT8};
    case ExportKind::Hash:
      return {H5T_STD_U64LE, H5T_NATIVE_UINT64};
    case ExportKind::Real:
      break;
  }
  return {H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE};
}

std::size_t element_size(ExportKind kind) {
  return kind == ExportKind::Real || kind == ExportKind::Tick || kind == ExportKind::Hash ? 8 : 1;
}

}  // namespace

struct Hdf5Export::Impl {
  std::string path;
  AtomicFile tmp;
  Id file;
  std::size_t columns = 0;
  std::vector<Id> datasets;
  // Each column's buffered rows as the bytes of its memory type.
  std::vector<std::vector<unsigned char>> buffers;
  std::size_t buffered = 0;
  hsize_t written = 0;
  std::string header_json;

  explicit Impl(const std::string& p) : path(p), tmp(p) {}

  void check(bool ok, const std::string& what) const {
    if (!ok) throw InputError(path, "HDF5 cannot " + what);
  }
  // A write's check: errno, cleared before the call, holds what the system call said (the file
  // size limit, a full disk).
  void check_write(bool ok, const std::string& what) const {
    const int err = errno;
    if (!ok) throw InputError(path, "HDF5 cannot " + what + (err != 0 ? ": " + write_error_text(err) : std::string()));
  }
  Id make(hid_t id, herr_t (*close)(hid_t), const std::string& what) const {
    check(id >= 0, what);
    return Id(id, close);
  }

  void string_attribute(hid_t obj, const std::string& name, const std::string& value) const {
    Id type = make(H5Tcopy(H5T_C_S1), H5Tclose, "copy the string type");
    check(H5Tset_size(type.get(), H5T_VARIABLE) >= 0 && H5Tset_cset(type.get(), H5T_CSET_UTF8) >= 0,
          "make the string type");
    Id space = make(H5Screate(H5S_SCALAR), H5Sclose, "make a scalar space");
    Id a = make(H5Acreate2(obj, name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
                "create the attribute " + name);
    const char* text = value.c_str();
    check(H5Awrite(a.get(), type.get(), &text) >= 0, "write the attribute " + name);
  }

  void strings_attribute(hid_t obj, const std::string& name, const std::vector<std::string>& values) const {
    Id type = make(H5Tcopy(H5T_C_S1), H5Tclose, "copy the string type");
    check(H5Tset_size(type.get(), H5T_VARIABLE) >= 0 && H5Tset_cset(type.get(), H5T_CSET_UTF8) >= 0,
          "make the string type");
    const hsize_t n = values.size();
    Id space = make(H5Screate_simple(1, &n, nullptr), H5Sclose, "make a space");
    Id a = make(H5Acreate2(obj, name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
                "create the attribute " + name);
    std::vector<const char*> texts;
    for (const std::string& v : values) texts.push_back(v.c_str());
    check(H5Awrite(a.get(), type.get(), texts.data()) >= 0, "write the attribute " + name);
  }

  // A numeric attribute of `rank` 0 (a scalar), 1 or 2 with the given dimensions.
  template <class T>
  void number_attribute(hid_t obj, const std::string& name, hid_t file_type, hid_t mem_type, const T* values, int rank,
                        const hsize_t* dims) const {
    Id space = rank == 0 ? make(H5Screate(H5S_SCALAR), H5Sclose, "make a scalar space")
                         : make(H5Screate_simple(rank, dims, nullptr), H5Sclose, "make a space");
    Id a = make(H5Acreate2(obj, name.c_str(), file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
                "create the attribute " + name);
    check(H5Awrite(a.get(), mem_type, values) >= 0, "write the attribute " + name);
  }

  // Every leaf of `j` as an attribute named by its path ("header.session.params.dt"): a string,
  // an int64, uint64 or float64 number, a bool as uint8 0/1, an array of numbers as a float64
  // vector, an array of equally long arrays of numbers as a float64 matrix (one row each), any
  // other array as its JSON text. A null has no attribute (the JSON text attribute holds it).
  void flatten(hid_t obj, const std::string& name, const json& j) const {
    if (j.is_object()) {
      for (const auto& [key, value] : j.items()) flatten(obj, name + "." + key, value);
    } else if (j.is_string()) {
      string_attribute(obj, name, j.get<std::string>());
    } else if (j.is_boolean()) {
      const std::uint8_t v = j.get<bool>() ? 1 : 0;
      number_attribute(obj, name, H5T_STD_U8LE, H5T_NATIVE_UINT8, &v, 0, nullptr);
    } else if (j.is_number_unsigned()) {
      const std::uint64_t v = j.get<std::uint64_t>();
      number_attribute(obj, name, H5T_STD_U64LE, H5T_NATIVE_UINT64, &v, 0, nullptr);
    } else if (j.is_number_integer()) {
      const std::int64_t v = j.get<std::int64_t>();
      number_attribute(obj, name, H5T_STD_I64LE, H5T_NATIVE_INT64, &v, 0, nullptr);
    } else if (j.is_number()) {
      const double v = j.get<double>();
      number_attribute(obj, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &v, 0, nullptr);
    } else if (j.is_array()) {
      array_attribute(obj, name, j);
    }
  }

  void array_attribute(hid_t obj, const std::string& name, const json& j) const {
    std::vector<double> v;
    bool numbers = !j.empty(), matrix = !j.empty() && j[0].is_array() && !j[0].empty();
    const std::size_t cols = matrix ? j[0].size() : 0;
    for (const json& e : j) {
      numbers = numbers && e.is_number();
      matrix = matrix && e.is_array() && e.size() == cols;
      if (matrix)
        for (const json& x : e) matrix = matrix && x.is_number();
    }
    if (numbers || matrix) {
      for (const json& e : j) {
        if (numbers) v.push_back(e.get<double>());
        if (matrix)
          for (const json& x : e) v.push_back(x.get<double>());
      }
      const hsize_t dims[2] = {j.size(), cols};
      number_attribute(obj, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, v.data(), numbers ? 1 : 2, dims);
    } else {
      string_attribute(obj, name, j.dump());
    }
  }
};

Hdf5Export::Hdf5Export(const std::string& path, const ReplayHeader& header) : impl_(std::make_unique<Impl>(path)) {
  Impl& m = *impl_;
  // No clean-up of the library at exit: after a failed write the file cannot be closed, and
  // HDF5 1.10's exit handler then crashes closing it again (its temporary is removed anyway).
  // Only a call before the library starts takes effect; later ones fail harmlessly.
  H5dont_atexit();
  // Errors are reported by the return values, as one line; HDF5's own stack trace stays quiet.
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  Id fapl = m.make(H5Pcreate(H5P_FILE_ACCESS), H5Pclose, "make the file access list");
  m.check(H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_V18, H5F_LIBVER_V18) >= 0, "keep to the 1.8 format");
  // The temporary is this process's alone: no lock (some file systems have none).
  m.check(H5Pset_file_locking(fapl.get(), false, true) >= 0, "switch file locking off");
  m.file = m.make(H5Fcreate(m.tmp.temp_path().c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get()), H5Fclose,
                  "create the file " + m.tmp.temp_path());
  m.columns = export_column_count(header.config);
  m.header_json = replay_header_json(header);
  const hsize_t zero = 0, unlimited = H5S_UNLIMITED, chunk = kChunkRows;
  for (std::size_t k = 0; k < m.columns; ++k) {
    const ExportColumn& c = kExportColumns[k];
    Id space = m.make(H5Screate_simple(1, &zero, &unlimited), H5Sclose, "make a space");
    Id dcpl = m.make(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, "make the dataset creation list");
    // Shuffle before deflate: the bytes of like significance together compress far better.
    m.check(H5Pset_chunk(dcpl.get(), 1, &chunk) >= 0 && H5Pset_shuffle(dcpl.get()) >= 0 &&
                H5Pset_deflate(dcpl.get(), 6) >= 0,
            "set the chunking and the filters");
    Id ds = m.make(
        H5Dcreate2(m.file.get(), c.name, types_of(c.kind).first, space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT),
        H5Dclose, std::string("create the dataset ") + c.name);
    m.string_attribute(ds.get(), "unit", c.unit);
    m.string_attribute(ds.get(), "description", c.description);
    m.datasets.push_back(std::move(ds));
    m.buffers.emplace_back();
    m.buffers.back().reserve(kChunkRows * element_size(c.kind));
  }
}

Hdf5Export::~Hdf5Export() = default;

void Hdf5Export::append(const ExportRow& row) {
  Impl& m = *impl_;
  for (std::size_t k = 0; k < m.columns; ++k) {
    std::vector<unsigned char>& b = m.buffers[k];
    const auto put = [&b](const auto& v) {
      const auto* p = reinterpret_cast<const unsigned char*>(&v);
      b.insert(b.end(), p, p + sizeof v);
    };
    switch (kExportColumns[k].kind) {
      case ExportKind::Real:
        put(row.real[k]);
        break;
      case ExportKind::Tick:
        put(static_cast<std::int64_t>(row.integer[k]));
        break;
      case ExportKind::Hash:
        put(row.integer[k]);
        break;
      case ExportKind::Flag:
      case ExportKind::Phase:
        put(static_cast<std::uint8_t>(row.integer[k]));
        break;
    }
  }
  if (++m.buffered == kChunkRows) flush();
}

void Hdf5Export::flush() {
  Impl& m = *impl_;
  if (m.buffered == 0) return;
  const hsize_t start = m.written, count = m.buffered, size = m.written + m.buffered;
  for (std::size_t k = 0; k < m.columns; ++k) {
    const hid_t ds = m.datasets[k].get();
    const char* name = kExportColumns[k].name;
    m.check(H5Dset_extent(ds, &size) >= 0, std::string("extend the dataset ") + name);
    Id file_space = m.make(H5Dget_space(ds), H5Sclose, "get a dataset's space");
    m.check(H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, &start, nullptr, &count, nullptr) >= 0,
            "select the rows to write");
    Id mem_space = m.make(H5Screate_simple(1, &count, nullptr), H5Sclose, "make a space");
    errno = 0;
    m.check_write(H5Dwrite(ds, types_of(kExportColumns[k].kind).second, mem_space.get(), file_space.get(), H5P_DEFAULT,
                           m.buffers[k].data()) >= 0,
                  std::string("write the dataset ") + name);
    m.buffers[k].clear();
  }
  m.written = size;
  m.buffered = 0;
}

void Hdf5Export::commit(const std::optional<RunSummary>& summary, std::uint64_t ticks, bool complete) {
  flush();
  Impl& m = *impl_;
  const hid_t root = m.file.get();
  std::vector<std::string> names;
  for (std::size_t k = 0; k < m.columns; ++k) names.emplace_back(kExportColumns[k].name);
  m.strings_attribute(root, "columns", names);
  m.number_attribute(root, "ticks", H5T_STD_U64LE, H5T_NATIVE_UINT64, &ticks, 0, nullptr);
  const std::uint8_t whole = complete ? 1 : 0;
  m.number_attribute(root, "complete", H5T_STD_U8LE, H5T_NATIVE_UINT8, &whole, 0, nullptr);
  m.string_attribute(root, "header_json", m.header_json);
  m.flatten(root, "header", json::parse(m.header_json));
  if (summary) {
    const std::string s = run_summary_json(*summary);
    m.string_attribute(root, "summary_json", s);
    m.flatten(root, "summary", json::parse(s));
  }
  errno = 0;
  m.check_write(H5Fflush(root, H5F_SCOPE_GLOBAL) >= 0, "write the file");
  m.datasets.clear();
  errno = 0;
  const herr_t closed = H5Fclose(m.file.release());
  m.check_write(closed >= 0, "close the file");
  m.tmp.commit();
}

}  // namespace sh
