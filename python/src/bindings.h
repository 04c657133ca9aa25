// Shared helpers of formbench's Python bindings: conversions between formbench's types and
// NumPy arrays / Python objects, JSON round trips through Python's json module.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "formbench/lib/error.h"
#include "formbench/lib/vec2.h"

namespace formbench::python {

namespace py = pybind11;

// Points [[x, y], ...] from any sequence or array of shape (k, 2); throws InputError naming what.
std::vector<Vec2> to_points(const py::handle& obj, const std::string& what);
// One point (x, y).
Vec2 to_point(const py::handle& obj, const std::string& what);
// An array of shape (k, 2), float64 (a copy: formbench's point lists are not strided).
py::array_t<double> points_array(const std::vector<Vec2>& pts);
py::array_t<double> doubles_array(const std::vector<double>& v);
py::array_t<bool> bools_array(const std::vector<bool>& v);
py::tuple point_tuple(Vec2 p);

// Python object (dict, list, numbers) <-> nlohmann::json, through Python's json module.
nlohmann::json to_json(const py::handle& obj);
py::object from_json(const nlohmann::json& j);

void bind_geometry(py::module_& m);
void bind_solvers(py::module_& m);
void bind_policy(py::module_& m);

}  // namespace formbench::python
