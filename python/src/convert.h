#pragma once
// Conversions between numpy arrays (and Python values) and the library's types, shared by the
// extension's source files. A refusal is an InvalidInput naming the argument, which the module
// raises as ValueError.

#include <lapdeform/arrays.h>
#include <lapdeform/deformation.h>
#include <lapdeform/types.h>

#include <optional>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <string>
#include <vector>

namespace lapdeform::python
{

namespace py = pybind11;

using RowMajorPositions = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;

[[noreturn]] void refuse(const std::string& what);

// "(n, 3)": the shape of `a` as numpy prints it.
std::string shape_of(const py::array& a);

// Any real array of shape (n, 3), in any layout or float type, as positions.
Positions to_positions(const py::handle& object, const char* name);

// An integer array of shape (m, 3) as faces.
Faces to_faces(const py::handle& object);

py::array_t<double> to_numpy(const Positions& x);
py::array_t<int> faces_numpy(const Mesh& mesh);
py::array_t<int> to_numpy(const VertexIndices& v);
py::array_t<double> to_numpy(const std::vector<double>& v);

// A vertex set: None (empty), a selection string of the driver ("slab:longest,0.9,1"), a
// boolean mask of #V, or vertex indices; sorted, without repeats.
VertexIndices to_indices(const py::handle& object, const char* name, const Mesh& mesh);

// A keyword's value as the driver would spell it.
std::string spelled(const py::handle& value);

// The deformation options of `preset` and the keywords: the driver's, read by the same code
// (`options::options_from`), refusals naming the keyword.
DeformationOptions to_options(const std::optional<std::string>& preset, const py::kwargs& keywords);

// The curve-editing functions and `CurveDeformer` (curve.cpp).
void add_curve_bindings(py::module_& m);

} // namespace lapdeform::python
