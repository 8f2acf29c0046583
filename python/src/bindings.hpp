// Shared pieces of the Python bindings (module stickslip._core).
//
// Each area of the library is bound in its own python/src/bind_<name>.cpp, which registers a
// setup function with STICKSLIP_PY_BINDING(order, fn), the way the CLI's subcommands register with
// STICKSLIP_COMMAND. Adding an area is one new file; module.cpp does not change. `order` fixes the
// registration order: types used as defaults or arguments by later files (Model, Parameters: 10)
// come first.
//
// Conventions every binding follows (docs/python.md):
//  - compute functions take `params` (None: the model's defaults) and a keyword-only `model`
//    (None: the model the parameters carry; a Model or a model name: the parameters re-bound to
//    it by name, see rebind) and release the GIL (py::gil_scoped_release) while the C++ work runs;
//  - results are C++ structs held by the Python object; their arrays are read-only numpy views
//    whose base is that object (no copy, and the memory lives as long as any view of it);
//  - to_json() returns the CLI's --json summary (the same stickslip::to_json functions), parsed
//    into Python objects by json.loads;
//  - stickslip::InputError becomes stickslip.InputError, a subclass of ValueError, with the
//    C++ message unchanged (the CLI prints the same text after "stickslip: error: "), except
//    that a function made from a request (request_binding.hpp) spells the request's fields as
//    its arguments ("rtol=1 ..." where the CLI says "--rtol 1 ...").
#pragma once

#include <pybind11/complex.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <Eigen/Core>
#include <complex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "stickslip/bifurcation/scan.hpp"
#include "stickslip/linear/polynomial.hpp"
#include "stickslip/model/parameters.hpp"

namespace stickslip::python {

namespace py = pybind11;

using BindingSetup = void (*)(py::module_& m);
bool register_binding(int order, BindingSetup setup);
std::vector<BindingSetup> registered_bindings();

/// A read-only numpy view of `data` (C++ memory owned by the object `base`), no copy.
template <class T>
py::array readonly_view(py::handle base, std::vector<py::ssize_t> shape, const T* data,
                        std::vector<py::ssize_t> strides = {}) {
  if (strides.empty()) {  // C order
    strides.assign(shape.size(), static_cast<py::ssize_t>(sizeof(T)));
    for (std::size_t i = shape.size(); i-- > 1;) strides[i - 1] = strides[i] * shape[i];
  }
  // An empty array still needs a valid pointer (numpy would allocate and own one otherwise).
  static const T empty[1] = {};
  py::array a(py::dtype::of<T>(), std::move(shape), std::move(strides), data ? data : empty, base);
  a.attr("flags").attr("writeable") = false;
  return a;
}

/// A read-only 1-d view of a vector member of the object `self`.
template <class T>
py::array vec_view(py::object self, const std::vector<T>& v) {
  return readonly_view(self, {static_cast<py::ssize_t>(v.size())}, v.data());
}

/// A read-only 1-d view of an Eigen vector member of the object `self`.
inline py::array vec_view(py::object self, const Eigen::VectorXd& v) {
  return readonly_view(self, {static_cast<py::ssize_t>(v.size())}, v.data());
}

/// A numpy array that takes ownership of a vector (moved to the heap, freed with the array).
template <class T>
py::array owning_array(std::vector<T>&& v, std::vector<py::ssize_t> shape) {
  auto* heap = new std::vector<T>(std::move(v));
  py::capsule owner(heap, [](void* p) { delete static_cast<std::vector<T>*>(p); });
  return py::array(py::dtype::of<T>(), std::move(shape), {}, heap->data(), owner);
}

/// nlohmann::json -> Python dict/list/float/... (via json.loads of the compact dump: the same
/// shortest round-trip numbers the CLI writes).
py::object to_python(const nlohmann::json& j);

/// The CLI's metadata block for a result computed from Python (argv is empty).
nlohmann::json python_metadata(const std::string& command, const Parameters& p);

/// The `model` argument of every function: None (nullopt), a Model, or a model name (that model
/// with its default options). @throws InputError for an unknown name, TypeError otherwise.
std::optional<Model> model_arg(const py::object& model);

/// `p` on `model`: p itself when it is already that model's; otherwise the model's defaults with
/// the value of every parameter whose name (or alias) p's model shares. @throws InputError if the
/// carried values are out of the new model's ranges.
Parameters rebind(const Parameters& p, const Model& model);

/// The parameters of a computation from the `params` and `model` arguments: params None -> the
/// model's defaults (the default model's without a model); a model -> params re-bound to it.
Parameters resolve_params(const std::optional<Parameters>& params, const py::object& model);

/// The model's state names, in order.
py::tuple state_names(const ModelInfo& info);

/// A state vector of the model as {name: value}.
py::dict state_dict(const Eigen::VectorXd& w, const ModelInfo& info);

/// Condition list -> Python list of Condition objects.
py::list conditions_list(const std::vector<Condition>& cs);

/// "a+bj" complex numbers for reprs, Python style.
std::string complex_text(const std::complex<double>& z);

/// The number of frictional contacts of a model (its switching functions of kind contact; one
/// v_r each).
inline int contact_count(const ModelInfo& info) {
  int n = 0;
  for (const SwitchingInfo& s : info.switching) n += s.kind == SwitchingKind::contact ? 1 : 0;
  return n;
}

/// The canonical name of parameter `name` (or an alias) of p's model. @throws InputError.
inline const std::string& canonical_name(const Parameters& p, const std::string& name) {
  return p.name(p.index(name));
}

}  // namespace stickslip::python

#define STICKSLIP_PY_CONCAT2(a, b) a##b
#define STICKSLIP_PY_CONCAT(a, b) STICKSLIP_PY_CONCAT2(a, b)
/// Register a binding setup function; `order` sets when it runs (lower first).
#define STICKSLIP_PY_BINDING(order, fn)                                 \
  static const bool STICKSLIP_PY_CONCAT(py_registered_, __LINE__) = \
      ::stickslip::python::register_binding(order, fn)
