// exodyn's Python module (_exodyn): declarations shared by its translation units.
#pragma once

#include <nanobind/eigen/dense.h>
#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>

#include <cstddef>
#include <stdexcept>
#include <string>

#include <exodyn/exodyn.hpp>

#include "fast_numpy.hpp"

namespace exodyn_py {

namespace nb = nanobind;

/// Raised (as exodyn.SingularError, a ValueError) when the mass matrix cannot be factored
/// at a state: a vertical link (cos psi = 0), a zero length, a singular model.
struct SingularError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// A 1-D float64 vector argument: a float64 NumPy array with unit stride (or any array
/// nanobind maps as an Eigen::Ref) is used in place, without a copy; anything else that NumPy
/// turns into a 1-D float64 array (a list, a tuple, an int array, a strided view) is
/// converted once into `storage`. Not a vector (a string, a 2-D array): a TypeError.
struct VecIn {
  const double* ptr = nullptr;
  Eigen::Index n = 0;
  Eigen::VectorXd storage;
  Eigen::Map<const Eigen::VectorXd> map() const { return Eigen::Map<const Eigen::VectorXd>(ptr, n); }
  Eigen::Index size() const { return n; }
  Eigen::VectorXd vector() const { return map(); }
};

void bindLibrary(nb::module_& m);
void bindSimulation(nb::module_& m);
void bindSweep(nb::module_& m);  ///< bind_sweep.cpp: design studies (exodyn.sweep)

}  // namespace exodyn_py

namespace nanobind {
namespace detail {

template <>
struct type_caster<exodyn_py::VecIn> {
  NB_TYPE_CASTER(exodyn_py::VecIn, const_name("numpy.typing.ArrayLike"))

  using Array = ndarray<const double, ndim<1>, device::cpu>;

  /// A view of `src` if it is a 1-D float64 array of unit stride (its memory, no copy).
  bool view(handle src, cleanup_list* cleanup) noexcept {
    make_caster<Array> c;
    if (!c.from_python(src, 0, cleanup)) return false;  // no conversion
    const Array& a = c.value;
    if (a.shape(0) > 1 && a.stride(0) != 1) return false;
    value.ptr = a.data();
    value.n = static_cast<Eigen::Index>(a.shape(0));
    return true;
  }

  bool from_python(handle src, uint8_t flags, cleanup_list* cleanup) noexcept {
    if (exodyn_py::fastnp::view(src.ptr(), &value.ptr, &value.n)) return true;  // the fast path
    if (PyUnicode_Check(src.ptr()) || PyBytes_Check(src.ptr()) || PyFloat_Check(src.ptr()) ||
        PyLong_Check(src.ptr()))
      return false;
    if (view(src, cleanup)) return true;
    if (!(flags & (uint8_t)cast_flags::convert)) return false;
    try {
      object arr = module_::import_("numpy").attr("ascontiguousarray")(src, "float64");
      if (cast<int>(arr.attr("ndim")) != 1 || !view(arr, cleanup)) return false;
      value.storage = value.map();  // a copy: `arr` dies with this call
      value.ptr = value.storage.data();
      return true;
    } catch (...) {
      return false;
    }
  }

  static handle from_cpp(const exodyn_py::VecIn& v, rv_policy policy, cleanup_list* cleanup) noexcept {
    return make_caster<Eigen::VectorXd>::from_cpp(v.vector(), policy, cleanup);
  }
};

}  // namespace detail
}  // namespace nanobind
