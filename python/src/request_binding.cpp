#include "request_binding.hpp"

namespace stickslip::python {

std::vector<BoundRequestInfo>& bound_requests() {
  static std::vector<BoundRequestInfo> v;
  return v;
}

std::string type_name(py::handle v) {
  return py::str(py::type::handle_of(v).attr("__name__")).cast<std::string>();
}

std::string request_docstring(const std::string& function, const std::string& intro,
                              const std::vector<FieldInfo>& fields,
                              const std::vector<std::string>& defaults) {
  auto arg = [&](std::size_t i) {
    return fields[i].required ? fields[i].keyword() : fields[i].keyword() + "=" + defaults[i];
  };
  std::string sig = function + "(params=None";
  for (std::size_t i = 0; i < fields.size(); ++i)
    if (!fields[i].keyword_only) sig += ", " + arg(i);
  sig += ", *";
  for (std::size_t i = 0; i < fields.size(); ++i)
    if (fields[i].keyword_only) sig += ", " + arg(i);
  sig += ", model=None)";
  // numpy-style sections (Parameters, Raises), as Sphinx's napoleon and IPython's help read them;
  // each argument is the CLI's option of the same name, its meaning the option's --help text.
  std::string doc = sig + "\n--\n\n" + intro +
                    "\n\nParameters\n----------\nparams : Parameters, optional\n"
                    "    The parameters; None: the model's defaults (the paper's Table 1 for the belt).\n";
  for (std::size_t i = 0; i < fields.size(); ++i) {
    const FieldInfo& f = fields[i];
    std::string allowed = f.allowed;
    if (allowed.empty() && f.max > f.min) allowed = fmt::format("an integer from {} to {}", f.min, f.max);
    const bool unit = !f.unit.empty() && f.meaning.find("[" + f.unit + "]") == std::string::npos;
    doc += fmt::format("{} : {}\n    {}{}{}\n", f.keyword(), f.required ? "required" : "default " + defaults[i],
                       f.meaning, unit ? " [" + f.unit + "]" : "",
                       allowed.empty() ? "" : " (allowed: " + allowed + ")");
  }
  doc += "model : Model or str, optional\n    The model to compute on, with params re-bound to it by name; "
         "None: the model params carry.\n\nRaises\n------\nInputError\n    Bad input (a ValueError), "
         "with the CLI's message naming this function's argument.\n";
  return doc;
}

namespace {

// stickslip._core.request_fields(): every function bound from a request, with its fields, for
// the test that the CLI's options and Python's arguments are the request's fields.
void setup(py::module_& m) {
  m.def("request_fields", [] {
    py::list out;
    for (const BoundRequestInfo& b : bound_requests()) {
      py::list fields;
      for (const FieldInfo& f : b.fields) {
        py::dict d;
        d["name"] = f.name;
        d["keyword"] = f.on_python() ? py::object(py::str(f.keyword())) : py::object(py::none());
        d["flag"] = f.on_cli() ? py::object(py::str(f.flag())) : py::object(py::none());
        d["flag_second"] = f.cli_second.empty() ? py::object(py::none()) : py::object(py::str(f.cli_second));
        d["meaning"] = f.meaning;
        d["unit"] = f.unit;
        d["allowed"] = f.allowed;
        d["keyword_only"] = f.keyword_only;
        d["required"] = f.required;
        fields.append(d);
      }
      py::dict e;
      e["command"] = b.command;
      e["function"] = b.function;
      e["fields"] = fields;
      out.append(e);
    }
    return out;
  }, "The commands bound from the library's requests: a list of dicts {command (the CLI's), "
     "function (Python's), fields: [{name, keyword (Python; None: CLI only), flag (CLI; None: "
     "Python only), flag_second, meaning, unit, allowed, keyword_only, required}]}.");
}

STICKSLIP_PY_BINDING(99, setup);

}  // namespace

}  // namespace stickslip::python
