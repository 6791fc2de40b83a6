#include "columns.hpp"

#include <memory>

namespace sh::python {

namespace {

// The numpy array over `v`'s own memory, which it then owns (a capsule deletes it with the array):
// no copy, so that the arrays of a long run take their own size once, not twice.
template <class T>
pybind11::array_t<T> take_array(std::vector<T>& v) {
  // Spare capacity (a column grown by push_back) is given back first, one column at a time.
  if (v.capacity() - v.size() > v.size() / 32) v.shrink_to_fit();
  auto owned = std::make_unique<std::vector<T>>(std::move(v));
  v = std::vector<T>();
  const pybind11::capsule free(owned.get(), [](void* p) { delete static_cast<std::vector<T>*>(p); });
  std::vector<T>* o = owned.release();
  return pybind11::array_t<T>(static_cast<pybind11::ssize_t>(o->size()), o->data(), free);
}

std::size_t real_columns(std::size_t columns) {
  std::size_t n = 0;
  for (std::size_t k = 0; k < columns; ++k) n += kExportColumns[k].kind == ExportKind::Real ? 1 : 0;
  return n;
}

std::size_t columns_of(bool hand) { return hand ? kExportColumnCount : kExportColumnCount - kExportHandColumnCount; }

}  // namespace

TickColumns::TickColumns(bool hand, std::size_t reserve) : columns_(columns_of(hand)), real_(real_columns(columns_)) {
  tick_.reserve(reserve), contact_.reserve(reserve), phase_.reserve(reserve), hash_.reserve(reserve);
  for (auto& c : real_) c.reserve(reserve);
}

void TickColumns::append(const Session& s, const TickInput& in, const TickOutput& out) {
  const ExportRow e = export_row(s, in, out);
  std::size_t r = 0;
  for (std::size_t k = 0; k < columns_; ++k) {
    switch (kExportColumns[k].kind) {
      case ExportKind::Tick:
        tick_.push_back(static_cast<std::int64_t>(e.integer[k]));
        break;
      case ExportKind::Flag:
        contact_.push_back(static_cast<std::uint8_t>(e.integer[k]));
        break;
      case ExportKind::Phase:
        phase_.push_back(static_cast<std::uint8_t>(e.integer[k]));
        break;
      case ExportKind::Hash:
        hash_.push_back(e.integer[k]);
        break;
      case ExportKind::Real:
        real_[r++].push_back(e.real[k]);
        break;
    }
  }
}

pybind11::dict TickColumns::take_dict() {
  pybind11::dict d;
  std::size_t r = 0;
  for (std::size_t k = 0; k < columns_; ++k) {
    const ExportColumn& c = kExportColumns[k];
    switch (c.kind) {
      case ExportKind::Tick:
        d[c.name] = take_array(tick_);
        break;
      case ExportKind::Flag:
        // The 0/1 bytes seen as bool (a view: no copy).
        d[c.name] = take_array(contact_).attr("view")("bool");
        break;
      case ExportKind::Phase:
        d[c.name] = take_array(phase_);
        break;
      case ExportKind::Hash:
        d[c.name] = take_array(hash_);
        break;
      case ExportKind::Real:
        d[c.name] = take_array(real_[r++]);
        break;
    }
  }
  return d;
}

pybind11::dict tick_dict(const Session& s, const TickInput& in, const TickOutput& out) {
  pybind11::dict d;
  const ExportRow e = export_row(s, in, out);
  const std::size_t columns = export_column_count(s.config());
  for (std::size_t k = 0; k < columns; ++k) {
    const ExportColumn& c = kExportColumns[k];
    if (c.kind == ExportKind::Real)
      d[c.name] = e.real[k];
    else if (c.kind == ExportKind::Flag)
      d[c.name] = out.contact.contact;
    else if (c.kind == ExportKind::Phase)
      d[c.name] = phase_name(out.phase);
    else
      d[c.name] = e.integer[k];
  }
  d["fault"] = out.fault;
  return d;
}

pybind11::dict metrics_dict(const Metrics& m) {
  pybind11::dict d;
  for (const MetricField& f : kMetricFields) visit_metric(f, m, [&](auto v) { d[f.key] = v; });
  return d;
}

void check_signals() {
  pybind11::gil_scoped_acquire gil;
  if (PyErr_CheckSignals() != 0) throw pybind11::error_already_set();
}

}  // namespace sh::python
