// A request's field table (requests/field.hpp) as a Python function: its keyword arguments, their
// defaults (the request's), its docstring and its text signature (so inspect.signature and help()
// show them) all come from the table. The function takes `params` first and a keyword-only
// `model` (bindings.hpp); each other argument converts to its field's member type (a TypeError
// names the argument), or through a converter of the binding (e.g. simulate's `initial`, a dict
// or a full state). A RequestError of validate() is raised as stickslip.InputError spelled with
// the Python arguments ("rtol=1 is out of range (allowed: 1e-14 <= rtol <= 1e-2)").
#pragma once

#include <functional>
#include <map>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "bindings.hpp"
#include "stickslip/requests/field.hpp"

namespace stickslip::python {

/// The commands bound from requests: (CLI command, Python function, fields), for the module's
/// exported table (stickslip._core.request_fields) and its test.
struct BoundRequestInfo {
  std::string command, function;
  std::vector<FieldInfo> fields;
};
std::vector<BoundRequestInfo>& bound_requests();

/// The docstring of a request function: its text signature ("name(params=None, ...)\n--\n\n",
/// CPython's convention for a builtin's signature), `intro`, and one line per argument.
std::string request_docstring(const std::string& function, const std::string& intro,
                              const std::vector<FieldInfo>& fields,
                              const std::vector<std::string>& defaults);

/// A Python value's type name for TypeErrors.
std::string type_name(py::handle v);

namespace detail {
template <class T>
std::string default_text(const T& v) {
  if constexpr (std::is_same_v<T, std::vector<Eigen::VectorXd>>)
    return v.empty() ? "None" : "...";
  else if constexpr (std::is_same_v<T, std::optional<double>> || std::is_same_v<T, std::optional<std::string>>)
    return v ? py::repr(py::cast(*v)).template cast<std::string>() : "None";
  else
    return py::repr(py::cast(v)).template cast<std::string>();
}
template <class T>
const char* expected(const T*) {
  if constexpr (std::is_same_v<T, bool>) return "a bool";
  else if constexpr (std::is_unsigned_v<T>) return "a non-negative int";
  else if constexpr (std::is_integral_v<T>) return "an int";
  else if constexpr (std::is_same_v<T, double>) return "a number";
  else if constexpr (std::is_same_v<T, std::optional<double>>) return "a number or None";
  else if constexpr (std::is_same_v<T, std::string>) return "a str";
  else if constexpr (std::is_same_v<T, std::optional<std::string>>) return "a str or None";
  else if constexpr (std::is_same_v<T, std::vector<std::string>>) return "a list of str";
  else if constexpr (std::is_same_v<T, std::pair<double, double>>) return "a pair of numbers";
  else return "an array";
}
template <class T>
void convert(const std::string& function, const FieldInfo& f, T& target, py::handle v) {
  try {
    if constexpr (std::is_same_v<T, std::optional<double>> || std::is_same_v<T, std::optional<std::string>>) {
      if (v.is_none()) target.reset();
      else target = v.cast<typename T::value_type>();
    } else if constexpr (std::is_same_v<T, std::vector<Eigen::VectorXd>>) {
      throw std::logic_error("field " + f.name + " needs a converter");
    } else {
      target = v.cast<T>();
    }
  } catch (const py::cast_error&) {
    throw py::type_error(fmt::format("{}(): {} must be {}, not {}", function, f.keyword(),
                                     expected(&target), type_name(v)));
  }
}
}  // namespace detail

template <class R>
using Converter = std::function<void(R& request, py::handle value, const Parameters& p)>;

/// Define `function` on `m` from R's fields. run(p, request) does the work (it releases the GIL)
/// and returns the result object. `converters` read arguments that are not their member's type.
template <class R, class Run>
void def_request(py::module_& m, const std::string& command, const std::string& function,
                 const std::string& intro, Run run, std::map<std::string, Converter<R>> converters = {}) {
  std::vector<FieldInfo> infos;
  std::vector<std::string> defaults;
  const R initial{};
  const std::vector<FieldInfo> spelled = field_infos<R>(Spelling::python);  // meanings with the keywords
  for (std::size_t i = 0; i < R::fields().size(); ++i) {
    const RequestField<R>& f = R::fields()[i];
    if (!f.info.on_python()) continue;
    infos.push_back(spelled[i]);
    // A field read by a converter (e.g. `initial`: a dict, texts or a state) defaults to None.
    // (A request without members, analyze's, has no field: the visit is not compiled for it,
    // where GCC would warn of a member read outside the empty object.)
    if constexpr (!std::is_empty_v<R>)
      defaults.push_back(converters.count(f.info.name)
                             ? std::string("None")
                             : std::visit([&](auto member) { return detail::default_text(initial.*member); },
                                          f.member));
  }
  bound_requests().push_back({command, function, spelled});
  // Positional order: params, then the fields that are not keyword-only, in table order.
  std::vector<std::string> positional = {"params"};
  for (const FieldInfo& f : infos)
    if (!f.keyword_only) positional.push_back(f.keyword());
  auto call = [function, infos, positional, run = std::move(run), converters = std::move(converters)](
                  py::args args, py::kwargs kwargs) -> py::object {
    std::map<std::string, py::handle> given;
    if (args.size() > positional.size())
      throw py::type_error(fmt::format("{}() takes at most {} positional arguments ({} given)", function,
                                       positional.size(), args.size()));
    for (std::size_t i = 0; i < args.size(); ++i) given[positional[i]] = args[i];
    for (const auto& [k, v] : kwargs) {
      const std::string key = py::str(k);
      bool known = key == "params" || key == "model";
      for (const FieldInfo& f : infos) known = known || f.keyword() == key;
      if (!known)
        throw py::type_error(fmt::format("{}() got an unexpected keyword argument '{}'", function, key));
      if (given.count(key))
        throw py::type_error(fmt::format("{}() got multiple values for argument '{}'", function, key));
      given[key] = v;
    }
    for (const FieldInfo& f : infos)
      if (f.required && !given.count(f.keyword()))
        throw py::type_error(fmt::format("{}() missing required argument '{}'", function, f.keyword()));
    std::optional<Parameters> params;
    if (given.count("params") && !given["params"].is_none()) {
      try {
        params = given["params"].cast<Parameters>();
      } catch (const py::cast_error&) {
        throw py::type_error(fmt::format("{}(): params must be a Parameters or None, not {}", function,
                                         type_name(given["params"])));
      }
    }
    const py::object model = given.count("model") ? py::reinterpret_borrow<py::object>(given["model"]) : py::none();
    const Parameters p = resolve_params(params, model);
    try {
      R r;
      for (const RequestField<R>& f : R::fields()) {
        if (!f.info.on_python() || !given.count(f.info.keyword())) continue;
        const py::handle v = given[f.info.keyword()];
        if (const auto c = converters.find(f.info.name); c != converters.end())
          c->second(r, v, p);
        else
          std::visit([&](auto member) { detail::convert(function, f.info, r.*member, v); }, f.member);
      }
      auto result = run(p, r);
      if constexpr (std::is_base_of_v<py::object, decltype(result)>)
        return result;  // already a Python object (basin's and map's dicts)
      else
        return py::cast(std::move(result));
    } catch (const RequestError& e) {
      throw InputError(e.spelled(Spelling::python));
    }
  };
  py::options options;
  options.disable_function_signatures();  // the docstring carries the signature itself
  m.def(function.c_str(), std::move(call), request_docstring(function, intro, infos, defaults).c_str());
}

}  // namespace stickslip::python
