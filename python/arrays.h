// NumPy arrays over hush's data without copies: a std::vector moved into the
// array's owner (a capsule), or a view of memory another Python object owns
// (the array's base keeps that object alive).
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstddef>
#include <utility>
#include <vector>

namespace hush::python {

namespace py = pybind11;

// The array of `shape` over `values`, which it takes over (no copy). The
// shape's product must be values.size().
template <class T>
py::array_t<T> MoveToArray(std::vector<T>&& values, std::vector<py::ssize_t> shape) {
  auto* owned = new std::vector<T>(std::move(values));
  py::capsule owner(owned, [](void* p) { delete static_cast<std::vector<T>*>(p); });
  return py::array_t<T>(std::move(shape), owned->data(), owner);
}

// A read-only view of `data` (C order, `shape`) kept alive by `base`.
template <class T>
py::array_t<T> ViewArray(const T* data, std::vector<py::ssize_t> shape, py::handle base) {
  py::array_t<T> array(std::move(shape), data, base);
  py::detail::array_proxy(array.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return array;
}

}  // namespace hush::python
