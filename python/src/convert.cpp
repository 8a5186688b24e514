// Conversions between numpy arrays and the library's types (convert.h).

#include "convert.h"

#include <lapdeform/errors.h>
#include <lapdeform/options/option_table.h>
#include <lapdeform/selection.h>

#include <algorithm>
#include <limits>
#include <map>

namespace lapdeform::python
{

[[noreturn]] void refuse(const std::string& what)
{
    throw InvalidInput(what);
}

std::string shape_of(const py::array& a)
{
    std::string s = "(";
    for (py::ssize_t k = 0; k < a.ndim(); ++k)
        s += (k > 0 ? ", " : "") + std::to_string(a.shape(k));
    return s + (a.ndim() == 1 ? ",)" : ")");
}

Positions to_positions(const py::handle& object, const char* name)
{
    const py::array raw = py::array::ensure(object);
    if (!raw ||
        !(raw.dtype().kind() == 'f' || raw.dtype().kind() == 'i' || raw.dtype().kind() == 'u'))
        refuse(std::string(name) + ": expected an array of real numbers");
    if (raw.ndim() != 2 || raw.shape(1) != 3)
        refuse(std::string(name) + ": expected shape (n, 3), got " + shape_of(raw));
    const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(raw);
    return Eigen::Map<const RowMajorPositions>(a.data(), a.shape(0), 3);
}

// An integer array of shape (m, 3) as faces.
Faces to_faces(const py::handle& object)
{
    const py::array raw = py::array::ensure(object);
    if (!raw || !(raw.dtype().kind() == 'i' || raw.dtype().kind() == 'u'))
        refuse("F: expected an array of integers");
    if (raw.ndim() != 2 || raw.shape(1) != 3)
        refuse("F: expected shape (m, 3), got " + shape_of(raw));
    const auto a = py::array_t<long long, py::array::c_style | py::array::forcecast>::ensure(raw);
    Faces f(a.shape(0), 3);
    const auto view = a.unchecked<2>();
    for (py::ssize_t i = 0; i < a.shape(0); ++i)
        for (py::ssize_t c = 0; c < 3; ++c)
        {
            const long long k = view(i, c);
            if (k < 0 || k > std::numeric_limits<int>::max())
                refuse("F: row " + std::to_string(i) + " has the index " + std::to_string(k) +
                       ", outside the vertices");
            f(i, c) = static_cast<int>(k);
        }
    return f;
}

py::array_t<double> to_numpy(const Positions& x)
{
    py::array_t<double> out({static_cast<py::ssize_t>(x.rows()), py::ssize_t{3}});
    Eigen::Map<RowMajorPositions>(out.mutable_data(), x.rows(), 3) = x;
    return out;
}

py::array_t<int> faces_numpy(const Mesh& mesh)
{
    const Faces f = faces_of(mesh);
    py::array_t<int> out({static_cast<py::ssize_t>(f.rows()), py::ssize_t{3}});
    Eigen::Map<Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>>(out.mutable_data(), f.rows(),
                                                                       3) = f;
    return out;
}

py::array_t<int> to_numpy(const VertexIndices& v)
{
    py::array_t<int> out(static_cast<py::ssize_t>(v.size()));
    std::copy(v.begin(), v.end(), out.mutable_data());
    return out;
}

py::array_t<double> to_numpy(const std::vector<double>& v)
{
    py::array_t<double> out(static_cast<py::ssize_t>(v.size()));
    std::copy(v.begin(), v.end(), out.mutable_data());
    return out;
}

// A vertex set: None (empty), a selection string of the driver ("slab:longest,0.9,1"), a
// boolean mask of #V, or vertex indices.
VertexIndices to_indices(const py::handle& object, const char* name, const Mesh& mesh)
{
    if (object.is_none())
        return {};
    if (py::isinstance<py::str>(object))
    {
        try
        {
            return select_vertices(object.cast<std::string>(), mesh);
        }
        catch (const Error& e)
        {
            refuse(std::string(name) + ": " + e.what());
        }
    }
    const py::array raw = py::array::ensure(object);
    if (!raw || raw.ndim() != 1)
        refuse(std::string(name) +
               ": expected vertex indices, a boolean mask or a selection string");
    const auto n = static_cast<long long>(mesh.n_vertices());
    VertexIndices v;
    if (raw.dtype().kind() == 'b')
    {
        if (raw.shape(0) != n)
            refuse(std::string(name) + ": a mask needs one entry per vertex (" + std::to_string(n) +
                   "), got " + std::to_string(raw.shape(0)));
        const auto booleans = py::array_t<bool, py::array::forcecast>::ensure(raw);
        const auto mask = booleans.unchecked<1>();
        for (py::ssize_t i = 0; i < raw.shape(0); ++i)
            if (mask(i))
                v.push_back(static_cast<int>(i));
        return v;
    }
    if (!(raw.dtype().kind() == 'i' || raw.dtype().kind() == 'u') && raw.shape(0) > 0)
        refuse(std::string(name) + ": expected integer vertex indices");
    const auto integers = py::array_t<long long, py::array::forcecast>::ensure(raw);
    const auto ids = integers.unchecked<1>();
    for (py::ssize_t i = 0; i < raw.shape(0); ++i)
    {
        if (ids(i) < 0 || ids(i) >= n)
            refuse(std::string(name) + ": index " + std::to_string(ids(i)) + " is outside [0, " +
                   std::to_string(n) + ")");
        v.push_back(static_cast<int>(ids(i)));
    }
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
    return v;
}

// A keyword's value as the driver would spell it.
std::string spelled(const py::handle& value)
{
    if (py::isinstance<py::bool_>(value))
        return value.cast<bool>() ? "true" : "false";
    if (py::isinstance<py::int_>(value))
        return std::to_string(value.cast<long long>());
    if (py::isinstance<py::float_>(value))
        return options::format_exact(value.cast<double>());
    if (py::isinstance<py::str>(value))
        return value.cast<std::string>();
    return py::str(value).cast<std::string>();
}

// The deformation options of `preset` and the keywords: the driver's, read by the same code
// (`options::options_from`), refusals naming the keyword.
DeformationOptions to_options(const std::optional<std::string>& preset, const py::kwargs& keywords)
{
    std::map<std::string, std::string, std::less<>> given;
    if (preset)
        given["preset"] = *preset;
    for (const auto& [key, value] : keywords)
        given[key.cast<std::string>()] = spelled(value);
    return options::options_from(given, "", options::Naming::Key);
}
} // namespace lapdeform::python
