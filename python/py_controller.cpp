#include "python/py_controller.hpp"

#include <utility>

#include "core/types.hpp"

namespace py = pybind11;

namespace usv::python {

namespace {
py::tuple state_tuple(const VesselState& x) {
  return py::make_tuple(x.eta[0], x.eta[1], x.eta[2], x.nu[0], x.nu[1], x.nu[2]);
}
py::tuple ref_tuple(const RefPoint& r) {
  return py::make_tuple(r.xd, r.yd, r.xd1, r.yd1, r.xd2, r.yd2, r.xd3, r.yd3);
}
// "a str", "a tuple of 2", ... : what a value is, for the messages.
std::string what_is(const py::handle& h) {
  const std::string t = py::str(py::type::of(h).attr("__name__"));
  if (py::isinstance<py::sequence>(h) && !py::isinstance<py::str>(h))
    return t + " of " + std::to_string(py::len(h));
  return t;
}
// "where: what[i]" for the messages, built only when one is raised.
std::string label(const std::string& where, const char* what, int i = -1) {
  return where + ": " + what + (i >= 0 ? "[" + std::to_string(i) + "]" : std::string());
}
// A real number (float, int, numpy scalar; not bool, str or a sequence), or an InputError
// "where: what: expected a real number, got T" (ValueError in Python, exit 2 in a command).
double read_number(const py::handle& h, const std::string& where, const char* what, int i = -1) {
  if (PyFloat_CheckExact(h.ptr())) return PyFloat_AS_DOUBLE(h.ptr());
  if (py::isinstance<py::bool_>(h) || py::isinstance<py::str>(h) || py::isinstance<py::bytes>(h) ||
      py::isinstance<py::sequence>(h) || !PyNumber_Check(h.ptr()))
    throw InputError(label(where, what, i) + ": expected a real number, got " + what_is(h));
  return py::float_(py::reinterpret_borrow<py::object>(h));
}
// n floats from a Python sequence into out, or an InputError naming where and what.
void read_floats(const py::handle& seq, int n, double* out, const std::string& where, const char* what) {
  if (!py::isinstance<py::sequence>(seq) || py::isinstance<py::str>(seq))
    throw InputError(label(where, what) + ": expected a sequence of " + std::to_string(n) +
                     " real numbers (state_size), got " + what_is(seq));
  const py::sequence s = py::reinterpret_borrow<py::sequence>(seq);
  if (static_cast<int>(py::len(s)) != n)
    throw InputError(label(where, what) + ": expected " + std::to_string(n) + " values (state_size), got " +
                     std::to_string(py::len(s)));
  for (int i = 0; i < n; ++i) out[i] = read_number(s[static_cast<std::size_t>(i)], where, what, i);
}
std::string joined(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s.empty() ? "none" : s;
}
// The attribute, or a null object when the object has none (an attribute set to
// None is there, and refused by the caller). Unlike hasattr, an exception
// that the attribute's property raises reaches the caller instead of meaning "absent".
py::object optional_attr(const py::handle& o, const char* name) {
  if (PyObject* r = PyObject_GetAttrString(o.ptr(), name)) return py::reinterpret_steal<py::object>(r);
  if (!PyErr_ExceptionMatches(PyExc_AttributeError)) throw py::error_already_set();
  PyErr_Clear();
  return py::object();
}
// The 4th value of compute(): a dict {channel: value} or a sequence of values,
// each declared channel exactly once, into diag[0..n-1].
void read_diagnostics(const py::handle& h, const std::vector<std::string>& channels, ControlDiagnostics& diag,
                      const std::string& where) {
  const int n = static_cast<int>(channels.size());
  if (py::isinstance<py::dict>(h)) {
    const py::dict d = py::reinterpret_borrow<py::dict>(h);
    for (const auto& [k, v] : d) {
      const std::string key = py::str(k);
      int i = 0;
      while (i < n && channels[static_cast<std::size_t>(i)] != key) ++i;
      if (i == n)
        throw InputError(where + ": unknown diagnostic \"" + key + "\" (declared in diagnostic_channels: " +
                         joined(channels) + ")");
      diag[i] = read_number(v, where, key.c_str());
    }
    if (static_cast<int>(py::len(d)) != n)
      throw InputError(where + ": the diagnostics dict must give every declared channel (" + joined(channels) +
                       "), got " + std::to_string(py::len(d)));
    return;
  }
  if (!py::isinstance<py::sequence>(h) || py::isinstance<py::str>(h))
    throw InputError(where + ": the 4th value must be a dict or a sequence of diagnostics, got " + what_is(h));
  read_floats(h, n, diag.value.data(), where, "diagnostics (one per diagnostic_channels entry)");
}
}  // namespace

PyController::PyController(py::object obj, const VirtualLawParams& /*guidance: not on the virtual law*/, json resolved)
    : obj_(std::move(obj)), resolved_(std::move(resolved)) {
  class_name_ = py::str(py::type::of(obj_).attr("__qualname__"));
  compute_where_ = "controller " + class_name_ + ".compute";
  if (!py::hasattr(obj_, "compute")) throw py::type_error("controller: " + class_name_ + " has no method compute");
  compute_ = obj_.attr("compute");
  // Both branches a plain object: a py::int_ on one side would convert the attribute with int().
  py::object n = optional_attr(obj_, "state_size");
  if (!n) n = py::int_(0);
  if (PyCallable_Check(n.ptr())) n = n();
  if (!py::isinstance<py::int_>(n) || py::isinstance<py::bool_>(n))
    throw py::value_error("controller " + class_name_ + ".state_size: must be an int in 0.." +
                          std::to_string(kMaxStateSize) + " (got " + what_is(n) + " " +
                          std::string(py::repr(n)).substr(0, 80) + ")");
  int overflow = 0;
  const long long size = PyLong_AsLongLongAndOverflow(n.ptr(), &overflow);
  if (overflow != 0 || size < 0 || size > kMaxStateSize)
    throw py::value_error("controller " + class_name_ + ".state_size: must be in 0.." + std::to_string(kMaxStateSize) +
                          " (got " + std::string(py::repr(n)).substr(0, 80) + ")");
  n_ = static_cast<int>(size);
  py::object c = optional_attr(obj_, "diagnostic_channels");
  if (c) {
    if (PyCallable_Check(c.ptr())) c = c();
    if (!py::isinstance<py::sequence>(c) || py::isinstance<py::str>(c))
      throw py::type_error("controller " + class_name_ + ".diagnostic_channels: must be a sequence of names");
    for (const auto& name : c) {
      if (!py::isinstance<py::str>(name))
        throw py::value_error("controller " + class_name_ + ".diagnostic_channels: every name must be a str (got " +
                              what_is(name) + ")");
      channels_.push_back(py::str(name));
    }
  }
  if (py::hasattr(obj_, "init_state")) init_ = obj_.attr("init_state");
  else if (n_ > 0) throw py::type_error("controller: " + class_name_ + " has states but no method init_state");
  if (resolved_.is_null()) resolved_ = json{{"type", kReservedControllerType}, {"class", class_name_}};
}

PyController::~PyController() {
  py::gil_scoped_acquire gil;  // the references are dropped with the GIL held
  init_ = py::object();
  compute_ = py::object();
  obj_ = py::object();
}

void PyController::init_state(const VesselState& x0, const RefPoint& ref0, double* xc) const {
  if (!init_) return;
  py::gil_scoped_acquire gil;
  const py::object r = init_(state_tuple(x0), ref_tuple(ref0));
  if (n_ > 0) read_floats(r, n_, xc, "controller " + class_name_ + ".init_state", "the returned value");
}

Vec3 PyController::compute(double t, const VesselState& x, const RefPoint& ref, const DisturbanceEstimate& d_hat,
                           const double* xc, double* xc_dot, ControlDiagnostics& diag) const {
  py::gil_scoped_acquire gil;
  py::tuple xs(n_);
  for (int i = 0; i < n_; ++i) xs[static_cast<std::size_t>(i)] = py::float_(xc[i]);
  const py::tuple dh = py::make_tuple(d_hat.tau_d_hat[0], d_hat.tau_d_hat[1], d_hat.tau_d_hat[2]);
  const py::object r = compute_(t, state_tuple(x), ref_tuple(ref), dh, xs);
  const std::string& where = compute_where_;
  if (!py::isinstance<py::sequence>(r) || py::isinstance<py::str>(r) || py::len(r) < 2 || py::len(r) > 4 ||
      (n_ > 0 && py::len(r) < 3))
    throw InputError(where + ": must return (tau_u, tau_r" + std::string(n_ > 0 ? ", xc_dot" : "[, xc_dot") +
                          "[, diagnostics]" + (n_ > 0 ? "" : "]") + "), got " + what_is(r));
  const py::sequence s = py::reinterpret_borrow<py::sequence>(r);
  const double tau_u = read_number(s[0], where, "tau_u"), tau_r = read_number(s[1], where, "tau_r");
  if (py::len(s) >= 3) read_floats(s[2], n_, xc_dot, where, "xc_dot");
  if (py::len(s) == 4) {
    read_diagnostics(s[3], channels_, diag, where);
  } else if (!channels_.empty()) {
    throw InputError(where + ": declares diagnostic_channels (" + joined(channels_) +
                          ") but returned no diagnostics");
  }
  return Vec3(tau_u, 0.0, tau_r);
}

json PyController::to_json() const { return resolved_; }

}  // namespace usv::python
