// The compiled module stickslip._core: the exception type and every registered binding
// (bind_*.cpp). The Python package stickslip (python/stickslip/__init__.py) re-exports it.
#include <algorithm>
#include <exception>
#include <string_view>
#include <fmt/format.h>
#include <utility>

#include "bindings.hpp"
#include "stickslip/io/output.hpp"
#include "stickslip/model/registry.hpp"
#include "stickslip/version.hpp"

namespace stickslip::python {

namespace {
std::vector<std::pair<int, BindingSetup>>& registry() {
  static std::vector<std::pair<int, BindingSetup>> r;
  return r;
}
}  // namespace

bool register_binding(int order, BindingSetup setup) {
  registry().emplace_back(order, setup);
  return true;
}

std::vector<BindingSetup> registered_bindings() {
  auto r = registry();
  std::stable_sort(r.begin(), r.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<BindingSetup> out;
  for (const auto& [order, fn] : r) out.push_back(fn);
  return out;
}

py::object to_python(const nlohmann::json& j) {
  // Leaked on purpose: a static py::object would be released after the interpreter ends.
  static const auto* loads = new py::object(py::module_::import("json").attr("loads"));
  return (*loads)(j.dump());
}

nlohmann::json python_metadata(const std::string& command, const Parameters& p) {
  return metadata_json(command, p, {});
}

std::optional<Model> model_arg(const py::object& model) {
  if (model.is_none()) return std::nullopt;
  if (py::isinstance<Model>(model)) return model.cast<Model>();
  if (py::isinstance<py::str>(model)) return make_model(model.cast<std::string>());
  throw py::type_error(fmt::format(
      "model must be a stickslip.Model, a model name or None, not {}",
      py::str(py::type::of(model).attr("__name__")).cast<std::string>()));
}

Parameters rebind(const Parameters& p, const Model& model) {
  if (p.model().same_as(model)) return p;
  const ParameterSet& to = model.parameter_set();
  std::vector<double> v = to.defaults();
  for (std::size_t i = 0; i < to.size(); ++i)
    if (const auto j = p.set().find(to.info(i).name)) v[i] = p[*j];
  return Parameters(model, std::move(v));
}

Parameters resolve_params(const std::optional<Parameters>& params, const py::object& model) {
  const std::optional<Model> m = model_arg(model);
  if (!params) return m ? m->defaults() : Parameters();
  return m ? rebind(*params, *m) : *params;
}

py::tuple state_names(const ModelInfo& info) {
  py::list names;
  for (const auto& s : info.states) names.append(s.name);
  return py::tuple(names);
}

py::dict state_dict(const Eigen::VectorXd& w, const ModelInfo& info) {
  py::dict d;
  for (std::size_t i = 0; i < info.states.size() && Eigen::Index(i) < w.size(); ++i)
    d[py::str(info.states[i].name)] = w[Eigen::Index(i)];
  return d;
}

py::list conditions_list(const std::vector<Condition>& cs) {
  py::list out;
  for (const auto& c : cs) out.append(py::cast(c));
  return out;
}

std::string complex_text(const std::complex<double>& z) {
  return fmt::format("{:.6g}{:+.6g}j", z.real(), z.imag());
}

}  // namespace stickslip::python

PYBIND11_MODULE(_core, m) {
  namespace sp = stickslip::python;
  m.doc() = "stickslip compiled core: stability and bifurcation analysis of friction oscillators "
            "(the paper's mass on a moving belt with LuGre friction by default; see "
            "docs/python.md).";
  m.attr("__version__") = stickslip::version;
  // Bad input: a ValueError subclass carrying the library's one-line message (the CLI's text).
  pybind11::register_exception<stickslip::InputError>(m, "InputError", PyExc_ValueError).doc() =
      "Bad input (a subclass of ValueError): an unknown model, option or parameter, a value out of "
      "range, a bad model file. The message is the library's one line, the one the CLI prints "
      "after 'stickslip: error: ', with the CLI's options spelled as the function's arguments.";
  // Tried before that translation (pybind11 tries the last registered first): the message is
  // decoded with "backslashreplace", so a byte that is not UTF-8 (a path or an origin given as
  // bytes) shows as \xNN. pybind11's own translation cannot decode it and raises the error with
  // an empty message.
  static const auto* input_error = new pybind11::object(m.attr("InputError"));  // leaked on purpose, as in to_python
  pybind11::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const stickslip::InputError& e) {
      const std::string_view what = e.what();
      PyObject* text = PyUnicode_DecodeUTF8(what.data(), static_cast<Py_ssize_t>(what.size()), "backslashreplace");
      PyErr_SetObject(input_error->ptr(), text);
      Py_XDECREF(text);
    }
  });

  // Condition is shared by analyze and hopf results.
  pybind11::class_<stickslip::Condition>(m, "Condition",
                                         "One stability or Liu condition with its value.")
      .def_readonly("name", &stickslip::Condition::name, "the condition, e.g. 'l0 > 0' or 'Delta_2 > 0'")
      .def_readonly("value", &stickslip::Condition::value,
                    "the value it tests: a coefficient, a Hurwitz determinant or its derivative")
      .def_readonly("holds", &stickslip::Condition::holds, "the condition is satisfied")
      .def("__repr__", [](const stickslip::Condition& c) {
        return fmt::format("Condition('{}', value={}, holds={})", c.name,
                           stickslip::format_double(c.value), c.holds ? "True" : "False");
      });

  for (auto setup : sp::registered_bindings()) setup(m);
}
