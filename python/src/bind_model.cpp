// stickslip.Model and stickslip.models(): the models of the registry (model/registry.hpp) by name
// and options, as the CLI's --model NAME --model-option KEY=VALUE and `stickslip models`.
//
//   Model()                                         the default model: the paper's belt, lugre
//   Model("belt_chain", blocks=5, friction="lugre_vd")
//   m.states, m.parameter_info, m.defaults(), m.parameters(sigma2=50)
//   models()                                        `stickslip models --json` as a dict
// A Model is a handle to one immutable model (copies share it); two compare equal when they have
// the same name and options. Bad names and options raise stickslip.InputError with the CLI's
// message.
#include <fmt/format.h>

#include <cctype>

#include <pybind11/eigen.h>

#include "bindings.hpp"
#include "stickslip/io/results_json.hpp"
#include "stickslip/model/model_concept.hpp"
#include "stickslip/model/registry.hpp"
#include "stickslip/models/file_model.hpp"

namespace stickslip::python {

// Defined in bind_parameters.cpp: keyword values onto a model's parameter values.
std::vector<double> apply_keywords(const ParameterSet& set, std::vector<double> values,
                                   const py::dict& kw);

namespace {

/// An option's text as Python shows it: an integer as int (blocks=5), anything else as str.
py::object option_value(const std::string& text) {
  std::size_t i = !text.empty() && text[0] == '-' ? 1 : 0;
  bool digits = i < text.size() && text.size() - i <= 18;
  for (std::size_t k = i; k < text.size() && digits; ++k)
    digits = std::isdigit(static_cast<unsigned char>(text[k])) != 0;
  // Only canonical integers ("5", not "05" or "-0"), so that str(int(text)) == text.
  if (digits && (text.size() - i == 1 || text[i] != '0') && text != "-0")
    return py::int_(std::stoll(text));
  return py::str(text);
}

/// A keyword value as option text: str as is, an int (not a bool) in decimal.
std::string option_text(const std::string& key, const py::handle& value) {
  if (py::isinstance<py::str>(value)) return value.cast<std::string>();
  if (PyLong_Check(value.ptr()) && !PyBool_Check(value.ptr()))
    return py::str(value).cast<std::string>();
  throw py::type_error(fmt::format("model option {} must be a str or an int, not {}", key,
                                   py::str(py::type::of(value).attr("__name__")).cast<std::string>()));
}

py::dict options_dict(const Model& m) {
  py::dict d;
  for (const auto& [k, v] : m.info().options) d[py::str(k)] = option_value(v);
  return d;
}

std::string repr(const Model& m) {
  std::string s = fmt::format("Model('{}'", m.name());
  for (const auto& [k, v] : m.info().options)
    s += fmt::format(", {}={}", k, py::repr(option_value(v)).cast<std::string>());
  return s + ")";
}

Model from_python(const std::string& name, const py::dict& kw) {
  ModelOptions options;
  for (const auto& [key, value] : kw) {
    const auto k = key.cast<std::string>();
    options.emplace_back(k, option_text(k, value));
  }
  return make_model(name, options);
}


void setup(py::module_& m) {
  py::class_<Model>(m, "Model",
      "A model by name with its options (the CLI's --model NAME --model-option KEY=VALUE): "
      "Model() is the default, the paper's belt with LuGre friction. models() lists every model, "
      "its options, states and parameters.")
      .def(py::init([](const std::string& name, const py::kwargs& kw) { return from_python(name, kw); }),
           py::arg("name") = "belt",
           "Model(name='belt', **options), e.g. Model('belt_chain', blocks=5, friction='lugre_vd'). "
           "Options not given take their defaults. Raises InputError (ValueError) for an unknown "
           "model or option or a bad value, with the CLI's message.")
      .def_static("from_file",
                  [](const std::string& path, const std::string& backend) {
                    return models::load_model_file(path, models::parse_file_backend(backend));
                  },
                  py::arg("path"), py::arg("backend") = "interpreter",
                  "The model of a model file (docs/model_files.md), checked like a compiler: a "
                  "mistake raises InputError (ValueError) with FILE:LINE:COLUMN and what is allowed. "
                  "backend='compiled' compiles the file's C++ once (about 20 s; cached by its hash "
                  "in $STICKSLIP_CACHE_DIR or ~/.cache/stickslip) for the speed of a built-in model.")
      .def_static("from_string",
                  [](const std::string& text, const std::string& origin, const std::string& backend) {
                    return models::model_from_string(text, origin, models::parse_file_backend(backend));
                  },
                  py::arg("text"), py::arg("origin") = "<string>", py::arg("backend") = "interpreter",
                  "The model of a model file's text; `origin` names it in messages; `backend` as "
                  "for from_file.")
      .def_property_readonly("name", [](const Model& x) { return x.name(); },
                             "the model's name, e.g. 'belt_chain' (a model file: its `name`)")
      .def_property_readonly("description", [](const Model& x) { return x.info().description; },
                             "what the model is, in one line")
      .def_property_readonly("options", &options_dict,
                             "the options as chosen, {key: value} (integers as int)")
      .def_property_readonly("option_info", [](const Model& x) {
        py::list out;
        for (const auto& o : x.info().option_info) {
          py::dict d;
          d["name"] = o.name;
          d["description"] = o.description;
          d["default"] = o.default_value;
          d["choices"] = o.choices;
          out.append(d);
        }
        return out;
      }, "every option the model accepts: name, description, default, choices (empty: any value)")
      .def_property_readonly("label", &Model::label, "e.g. 'belt_chain(blocks=5, friction=lugre)'")
      .def_property_readonly("dim", &Model::dim, "the number of states n")
      .def_property_readonly("states", [](const Model& x) {
        py::list out;
        for (const auto& s : x.info().states) out.append(py::make_tuple(s.name, s.unit));
        return out;
      }, "the states as (name, unit), in order")
      .def_property_readonly("state_names", [](const Model& x) { return state_names(x.info()); },
                             "the state names, in order (a tuple)")
      .def_property_readonly("contacts", [](const Model& x) { return contact_count(x.info()); },
                             "the number of frictional contacts (one v_r each)")
      .def_property_readonly("parameter_info", [](const Model& x) {
        return to_python(parameters_list_json(x.parameter_set()));
      }, "the parameters as dicts: name, unit, default, range, description, aliases "
         "(the parameters of `stickslip models --json`)")
      .def_property_readonly("parameter_names", [](const Model& x) {
        py::list names;
        for (const auto& i : x.parameter_set().infos()) names.append(i.name);
        return py::tuple(names);
      }, "the parameter names, in order (a tuple; aliases not included)")
      .def("defaults", &Model::defaults, "The model's default Parameters.")
      .def("parameters", [](const Model& x, const py::kwargs& kw) {
             return Parameters(x, apply_keywords(x.parameter_set(), x.parameter_set().defaults(), kw));
           },
           "Parameters of this model: the defaults with the given values, e.g. "
           "m.parameters(sigma2=50, kc=10) (the same as Parameters(model=m, ...)).")
      .def("rhs", [](const Model& x, const Parameters& p, const Eigen::VectorXd& w) {
             const Parameters q = rebind(p, x);
             py::gil_scoped_release nogil;
             return x.impl().rhs(q, w);  // checks the state's size
           }, py::arg("params"), py::arg("state"),
           "The vector field dw/dt at a state (a new array, shape (dim,)).")
      .def("jacobian", [](const Model& x, const Parameters& p, const Eigen::VectorXd& w) {
             const Parameters q = rebind(p, x);
             py::gil_scoped_release nogil;
             return x.impl().jacobian(q, w);
           }, py::arg("params"), py::arg("state"),
           "The Jacobian df/dw at a state by automatic differentiation (a new array, (dim, dim)).")
      .def("initial_state", [](const Model& x, const Parameters& p) {
             return x.impl().initial_state(rebind(p, x));
           }, py::arg("params"),
           "The model's default initial state of a simulation (for the belt the paper's: 0.01 m, "
           "v_b, 1.1e-5 m).")
      .def("to_json", [](const Model& x) { return to_python(model_json(x.info())); },
           "The model block of every --json summary: {name, options, states}.")
      .def("__repr__", &repr)
      .def("__eq__", [](const Model& a, const py::object& b) -> py::object {
        if (!py::isinstance<Model>(b)) return py::reinterpret_borrow<py::object>(Py_NotImplemented);
        return py::bool_(a.same_as(b.cast<Model>()));
      })
      .def("__hash__", [](const Model& x) { return py::hash(py::str(x.label())); })
      .def(py::pickle(
          [](const Model& x) { return py::make_tuple(x.name(), options_dict(x)); },
          [](const py::tuple& t) {
            if (t.size() != 2) throw std::runtime_error("bad pickled Model");
            return from_python(t[0].cast<std::string>(), t[1].cast<py::dict>());
          }));

  m.def("models", [] { return to_python(models_json()); },
        "Every model and friction law with their options, states and parameters: the dict of "
        "`stickslip models --json` ({'models': [...], 'friction_laws': [...]}).");
}

STICKSLIP_PY_BINDING(5, setup);

}  // namespace
}  // namespace stickslip::python
