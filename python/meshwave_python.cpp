// The `meshwave` Python module: the public API of <meshwave/meshwave.h>
// with numpy arrays in and out (docs/PYTHON.md). Positions are float64
// arrays of shape (n, 3); triangles integer arrays of shape (f, 3). The
// library's exceptions become meshwave.Error and its subclasses, with the
// same one-line messages the command line prints. The GIL is released while
// a session prepares, edits, filters or writes.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <cstring>
#include <optional>
#include <string>
#include <vector>

#include "meshwave/meshwave.h"

namespace py = pybind11;
using meshwave::api::Triangle;
using meshwave::api::Vec3;

namespace {

std::string shape_text(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t d = 0; d < a.ndim(); ++d) s += (d ? ", " : "") + std::to_string(a.shape(d));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

// An (n, 3) array of numbers (any array-like numpy converts) as points.
std::vector<Vec3> points_from(const py::handle& object, const std::string& what) {
  const auto array = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(object);
  if (!array) throw meshwave::InputError(what + ": expected an array of shape (n, 3) of numbers");
  if (array.ndim() != 2 || array.shape(1) != 3)
    throw meshwave::InputError(what + ": expected an array of shape (n, 3), got shape " + shape_text(array));
  std::vector<Vec3> points(static_cast<std::size_t>(array.shape(0)));
  if (!points.empty()) std::memcpy(points.data(), array.data(), points.size() * sizeof(Vec3));
  return points;
}

// An (f, 3) array of non-negative integers as triangles.
std::vector<Triangle> triangles_from(const py::handle& object, const std::string& what) {
  const py::array any = py::array::ensure(object);
  if (!any) throw meshwave::InputError(what + ": expected an array of shape (f, 3) of vertex indices");
  const char kind = any.dtype().kind();
  if (any.size() > 0 && kind != 'i' && kind != 'u')
    throw meshwave::InputError(what + ": expected integer vertex indices, got dtype " +
                               py::str(any.dtype()).cast<std::string>());
  const auto array = py::array_t<long long, py::array::c_style | py::array::forcecast>::ensure(any);
  if (!array || array.ndim() != 2 || array.shape(1) != 3)
    throw meshwave::InputError(what + ": expected an array of shape (f, 3), got shape " + shape_text(any));
  std::vector<Triangle> triangles(static_cast<std::size_t>(array.shape(0)));
  const long long* data = array.data();
  for (std::size_t f = 0; f < triangles.size(); ++f)
    for (int c = 0; c < 3; ++c) {
      const long long v = data[3 * f + c];
      if (v < 0 || v > 0xffffffffll)
        throw meshwave::InputError(what + "[" + std::to_string(f) + "] has vertex index " +
                                   std::to_string(v) + " (expected 0 .. 2^32 - 1)");
      triangles[f][c] = static_cast<std::uint32_t>(v);
    }
  return triangles;
}

py::array_t<double> points_array(const std::vector<Vec3>& points) {
  py::array_t<double> array({static_cast<py::ssize_t>(points.size()), py::ssize_t(3)});
  if (!points.empty()) std::memcpy(array.mutable_data(), points.data(), points.size() * sizeof(Vec3));
  return array;
}

py::array_t<long long> triangles_array(const std::vector<Triangle>& triangles) {
  py::array_t<long long> array({static_cast<py::ssize_t>(triangles.size()), py::ssize_t(3)});
  long long* data = array.mutable_data();
  for (std::size_t f = 0; f < triangles.size(); ++f)
    for (int c = 0; c < 3; ++c) data[3 * f + c] = triangles[f][c];
  return array;
}

meshwave::api::EditSessionOptions session_options(std::optional<int> mesh, std::int64_t resolution,
                                                  const std::string& sampling, const std::string& backend,
                                                  const std::string& wavelet, std::int64_t proxy_vertices,
                                                  const std::string& frames,
                                                  const std::string& filter_transform, bool tangent_guard) {
  meshwave::api::EditSessionOptions options;
  options.mesh = mesh ? *mesh : -1;
  if (mesh && *mesh < 0)
    throw meshwave::UsageError("mesh " + std::to_string(*mesh) +
                               ": expected a mesh index >= 0 (or None: the only mesh with triangles)");
  options.resolution = resolution;
  options.sampling = sampling;
  options.backend = backend;
  options.wavelet = wavelet;
  options.proxy_vertices = proxy_vertices;
  options.frames = frames;
  options.filter_transform = filter_transform;
  options.tangent_guard = tangent_guard;
  return options;
}

// The Python classes of the C++ exceptions (created once, kept for the
// interpreter's life).
struct ErrorTypes {
  PyObject* error = nullptr;
  PyObject* input = nullptr;
  PyObject* topology = nullptr;
  PyObject* solver = nullptr;
  PyObject* io = nullptr;
  PyObject* usage = nullptr;
  PyObject* vulkan = nullptr;
};
ErrorTypes& error_types() {
  static ErrorTypes types;
  return types;
}

PyObject* add_error(py::module_& m, const char* name, std::initializer_list<PyObject*> bases,
                    const char* doc) {
  py::tuple base_tuple(bases.size());
  std::size_t k = 0;
  for (PyObject* b : bases) base_tuple[k++] = py::reinterpret_borrow<py::object>(b);
  const std::string qualified = std::string("meshwave.") + name;
  PyObject* type = PyErr_NewExceptionWithDoc(qualified.c_str(), doc, base_tuple.ptr(), nullptr);
  if (!type) throw py::error_already_set();
  m.attr(name) = py::reinterpret_borrow<py::object>(type);
  return type;  // the new reference is kept: error_types() lives as long as the interpreter
}

void register_errors(py::module_& m) {
  ErrorTypes& t = error_types();
  t.error = add_error(m, "Error", {PyExc_Exception}, "Base of every meshwave error.");
  t.input = add_error(m, "InputError", {t.error, PyExc_ValueError},
                      "The input is malformed: a file, accessor, index, array or option value is wrong.");
  t.topology = add_error(m, "TopologyError", {t.input},
                         "The mesh has the wrong topology for the operation (non-manifold, ...).");
  t.solver = add_error(m, "SolverError", {t.error, PyExc_RuntimeError}, "A numerical solve failed.");
  t.io = add_error(m, "IoError", {t.error, PyExc_OSError}, "A file could not be read or written.");
  t.usage = add_error(m, "UsageError", {t.error, PyExc_ValueError},
                      "The API was used wrongly (an option value out of its range).");
  t.vulkan = add_error(m, "VulkanError", {t.error, PyExc_RuntimeError},
                       "A Vulkan call failed or no usable device exists.");
  py::register_exception_translator([](std::exception_ptr p) {
    const ErrorTypes& t = error_types();
    try {
      if (p) std::rethrow_exception(p);
    } catch (const meshwave::TopologyError& e) {
      PyErr_SetString(t.topology, e.what());
    } catch (const meshwave::InputError& e) {
      PyErr_SetString(t.input, e.what());
    } catch (const meshwave::SolverError& e) {
      PyErr_SetString(t.solver, e.what());
    } catch (const meshwave::IoError& e) {
      PyErr_SetString(t.io, e.what());
    } catch (const meshwave::UsageError& e) {
      PyErr_SetString(t.usage, e.what());
    } catch (const meshwave::VulkanError& e) {
      PyErr_SetString(t.vulkan, e.what());
    } catch (const meshwave::Error& e) {
      PyErr_SetString(t.error, e.what());
    }
  });
}

}  // namespace

PYBIND11_MODULE(meshwave, m) {
  m.doc() =
      "meshwave: edit triangle meshes in the wavelet domain (Vulkan compute). "
      "load() an asset, open an EditSession on one of its meshes (or on vertex and triangle arrays), "
      "edit() it through its proxy or filter() its spectrum, save() the result. See docs/PYTHON.md.";
  m.attr("__version__") = meshwave::api::version();
  register_errors(m);

  py::class_<meshwave::api::MeshSummary>(m, "MeshSummary", "What load() found in one mesh of a file.")
      .def_readonly("index", &meshwave::api::MeshSummary::index, "glTF mesh index (0 for OFF/OBJ/PLY)")
      .def_readonly("name", &meshwave::api::MeshSummary::name)
      .def_readonly("vertices", &meshwave::api::MeshSummary::vertices,
                    "raw vertices: the rows of EditSession.positions()")
      .def_readonly("triangles", &meshwave::api::MeshSummary::triangles)
      .def_readonly("welded_vertices", &meshwave::api::MeshSummary::welded_vertices,
                    "vertices after welding (what the pipeline works on)")
      .def("__repr__", [](const meshwave::api::MeshSummary& s) {
        return "MeshSummary(index=" + std::to_string(s.index) + ", name='" + s.name +
               "', vertices=" + std::to_string(s.vertices) + ", triangles=" + std::to_string(s.triangles) +
               ")";
      });

  py::class_<meshwave::api::Asset>(m, "Asset", "A parsed glTF (.gltf, .glb) or OFF/OBJ/PLY file.")
      .def_property_readonly("path", &meshwave::api::Asset::path)
      .def_property_readonly("meshes", &meshwave::api::Asset::meshes,
                             "a MeshSummary per mesh, in index order")
      .def(
          "positions",
          [](const meshwave::api::Asset& a, int mesh) { return points_array(a.positions(mesh)); },
          py::arg("mesh") = 0, "The raw vertex positions of a mesh, (V, 3) float64.")
      .def("__repr__", [](const meshwave::api::Asset& a) {
        return "meshwave.Asset('" + a.path().string() + "', " + std::to_string(a.meshes().size()) +
               " meshes)";
      });

  m.def(
      "load",
      [](const std::filesystem::path& path) {
        py::gil_scoped_release release;
        return meshwave::api::load_asset(path);
      },
      py::arg("path"), "Reads and checks every mesh of a .gltf, .glb, .off, .obj or .ply file.");

  m.def(
      "write_mesh",
      [](const std::filesystem::path& path, const py::object& vertices, const py::object& triangles) {
        const auto v = points_from(vertices, "vertices");
        const auto t = triangles_from(triangles, "triangles");
        py::gil_scoped_release release;
        meshwave::api::write_mesh(path, v, t);
      },
      py::arg("path"), py::arg("vertices"), py::arg("triangles"),
      "Writes vertices (V, 3) and triangles (F, 3) as a .glb, .gltf, .off, .obj or .ply file.");

  using meshwave::api::EditSession;
  py::class_<EditSession>(m, "EditSession",
                          "The prepared pipeline of one mesh: parameterization, proxy, sampling grid and "
                          "spectrum, computed once; each edit() or filter() then costs one synthesis.")
      .def(py::init([](const meshwave::api::Asset& asset, std::optional<int> mesh, std::int64_t resolution,
                       const std::string& sampling, const std::string& backend, const std::string& wavelet,
                       std::int64_t proxy_vertices, const std::string& frames,
                       const std::string& filter_transform, bool tangent_guard) {
             const auto options = session_options(mesh, resolution, sampling, backend, wavelet,
                                                  proxy_vertices, frames, filter_transform, tangent_guard);
             py::gil_scoped_release release;
             return EditSession(asset, options);
           }),
           py::arg("asset"), py::arg("mesh") = py::none(), py::arg("resolution") = 256,
           py::arg("sampling") = "adaptive", py::arg("backend") = "gpu", py::arg("wavelet") = "",
           py::arg("proxy_vertices") = 0, py::arg("frames") = "world",
           py::arg("filter_transform") = "stationary", py::arg("tangent_guard") = true,
           "A session for mesh `mesh` of `asset` (None: its only mesh with triangles).")
      .def(py::init([](const py::object& vertices, const py::object& triangles, std::int64_t resolution,
                       const std::string& sampling, const std::string& backend, const std::string& wavelet,
                       std::int64_t proxy_vertices, const std::string& frames,
                       const std::string& filter_transform, bool tangent_guard) {
             const auto options = session_options(std::nullopt, resolution, sampling, backend, wavelet,
                                                  proxy_vertices, frames, filter_transform, tangent_guard);
             const auto v = points_from(vertices, "vertices");
             const auto t = triangles_from(triangles, "triangles");
             py::gil_scoped_release release;
             return EditSession(v, t, options);
           }),
           py::arg("vertices"), py::arg("triangles"), py::kw_only(), py::arg("resolution") = 256,
           py::arg("sampling") = "adaptive", py::arg("backend") = "gpu", py::arg("wavelet") = "",
           py::arg("proxy_vertices") = 0, py::arg("frames") = "world",
           py::arg("filter_transform") = "stationary", py::arg("tangent_guard") = true,
           "A session for a mesh given as arrays: vertices (V, 3) and counter-clockwise triangles (F, 3).")
      .def_property_readonly("mesh", &EditSession::mesh_index, "the mesh's index in its asset")
      .def_property("frames", &EditSession::frames, &EditSession::set_frames,
                    "how later edits move the details: \"world\" (in xyz, the paper's synthesis) or "
                    "\"local\" (turned with the proxy's local frames)")
      .def(
          "positions", [](const EditSession& s) { return points_array(s.positions()); },
          "The mesh's own vertices, (V, 3), in their raw order.")
      .def(
          "proxy_positions", [](const EditSession& s) { return points_array(s.proxy_positions()); },
          "The proxy's vertices, (n, 3): what edit() moves.")
      .def(
          "proxy_triangles", [](const EditSession& s) { return triangles_array(s.proxy_triangles()); },
          "The proxy's triangles, (m, 3).")
      .def(
          "edit",
          [](EditSession& s, const py::object& proxy_positions, const std::string& filter) {
            const auto moved = points_from(proxy_positions, "proxy_positions");
            std::vector<Vec3> out;
            {
              py::gil_scoped_release release;
              out = s.edit(moved, filter);
            }
            return points_array(out);
          },
          py::arg("proxy_positions"), py::arg("filter") = "smooth-deformation",
          "New positions (V, 3) for moved proxy positions, through a filter preset or filter JSON file.")
      .def(
          "filter",
          [](EditSession& s, const std::string& filter) {
            std::vector<Vec3> out;
            {
              py::gil_scoped_release release;
              out = s.filter(filter);
            }
            return points_array(out);
          },
          py::arg("filter"),
          "The filter applied to the mesh's own spectrum, proxy unmoved: positions (V, 3).")
      .def(
          "save",
          [](const EditSession& s, const std::filesystem::path& path, const py::object& positions) {
            const auto p = points_from(positions, "positions");
            py::gil_scoped_release release;
            s.save(path, p);
          },
          py::arg("path"), py::arg("positions"),
          "Writes the asset with this mesh's positions (V, 3) replaced, everything else kept.");
}
