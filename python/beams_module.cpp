// The Python module `beams` (docs/python.md): scenes, simulation, triangulation, precision
// maps, pose estimation, tracking and images as numpy arrays and dicts. A thin layer: every
// number comes from the engine (engine/) or from the writers the `beams` commands use
// (workbench/), the drawing from the drawing module libbeams_draw.so (workbench/drawing/).
// Bad input raises beams.InputError (a ValueError) with the loader's or checker's message,
// a failure at run time beams.RuntimeFailure (a RuntimeError). The GIL is released while the
// engine works.
#include <dlfcn.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "engine/grid.h"
#include "engine/onboard/units.h"
#include "engine/onboard_defs.h"
#include "engine/pose.h"
#include "engine/precision_map.h"
#include "engine/simulate.h"
#include "engine/track.h"
#include "workbench/cli_common.h"
#include "workbench/drawing/drawing.h"
#include "workbench/json_documents.h"

#ifndef BEAMS_PYTHON_DRAWING_BUILD_RELDIR
#error "BEAMS_PYTHON_DRAWING_BUILD_RELDIR: the drawing module's folder relative to this module's in the build tree, set by CMake"
#endif
#ifndef BEAMS_PYTHON_DRAWING_INSTALL_RELDIR
#error "BEAMS_PYTHON_DRAWING_INSTALL_RELDIR: the drawing module's folder relative to this module's once installed, set by CMake"
#endif

namespace py = pybind11;

namespace beams::python {

namespace {

using cli::InputError;

// a loaded scene file: the description and where it came from (beams.render draws the file).
struct Scene {
  SceneDef def;
  std::string path;           // as given, for messages
  std::string absolute_path;  // the file beams.render reads, whatever the working folder
};

// the scene with `seed` in place of its own.
SceneDef Seeded(const Scene& scene, const std::optional<uint64_t>& seed) {
  SceneDef def = scene.def;
  if (seed) def.seed = *seed;
  return def;
}

void RequireRobots(const Scene& scene) {
  if (scene.def.robots.empty()) throw InputError(scene.path + ": robots: expected at least one robot, found none");
}

// this module's file, from the address of one of its functions.
std::filesystem::path ModuleFile() {
  Dl_info info{};
  if (!::dladdr(reinterpret_cast<void*>(&ModuleFile), &info) || !info.dli_fname) return {};
  return std::filesystem::path(info.dli_fname);
}

// the drawing module takes the beams::cli functions from its host (workbench/drawing/host.list):
// this module exports them (exports.map) and is put in the global scope before the first
// image; Python itself opens extension modules locally.
const cli::DrawingModule& Drawing() {
  static const bool promoted = [] {
    const std::string self = ModuleFile().string();
    return !self.empty() && ::dlopen(self.c_str(), RTLD_NOW | RTLD_NOLOAD | RTLD_GLOBAL) != nullptr;
  }();
  if (!promoted) throw cli::RuntimeFailure("the beams module cannot share its functions with the drawing module");
  return cli::Drawing();
}

// ---- beams.simulate: the rows of `beams simulate --format json` (JSON Lines), one per turn, robot and beacon.

struct SimulateRow {
  int64_t turn = 0;
  int robot = 0;
  int beacon = 0;
  const char* status = "";
  double true_deg = NAN, phi_r_deg = NAN, phi_f_deg = NAN, phi_b_deg = NAN, phi_c_deg = NAN, phi_w_deg = NAN,
         error_deg = NAN;
  double window_deg = NAN, distance_m = NAN;
  const char* decoder = "";  // empty when no window was seen
  int64_t bad_durations = -1;
  std::vector<int> code_hits;
  std::string reason;
};

SimulateRow Row(const SceneDef& scene, const TurnRecord& rec, const Observation& o) {
  SimulateRow row;
  row.turn = rec.turn;
  row.robot = rec.robot;
  row.beacon = o.beacon;
  row.status = ToString(o.status);
  if (o.in_range) {
    row.true_deg = RadToDeg(o.truth.bearing_rad);
    row.window_deg = RadToDeg(o.truth.window_rad);
    row.distance_m = o.truth.distance_m;
  }
  if (o.status != ObservationStatus::kMissed) {
    const Detection& d = o.detection;
    row.phi_r_deg = RadToDeg(d.phi_r_rad);
    row.phi_f_deg = RadToDeg(d.phi_f_rad);
    row.phi_b_deg = RadToDeg(d.phi_b_rad);
    row.phi_c_deg = RadToDeg(o.phi_c_rad);
    row.phi_w_deg = RadToDeg(d.phi_w_rad);
    row.error_deg = RadToDeg(o.error_rad);
    row.decoder = ToString(d.status);
    row.bad_durations = d.bad_durations;
    row.code_hits = d.code_hits;
  }
  row.reason = ObservationReason(scene, o);
  return row;
}

size_t Widest(const std::vector<std::string>& texts) {
  size_t w = 1;
  for (const std::string& t : texts) w = std::max(w, t.size());
  return w;
}

// a column of texts as numpy unicode of their widest width.
py::object TextColumn(const std::vector<std::string>& texts) {
  py::list items;
  for (const std::string& t : texts) items.append(py::str(t));
  return py::module_::import("numpy").attr("array")(items, py::arg("dtype") = "U" + std::to_string(Widest(texts)));
}

template <typename T, typename F>
py::array_t<T> NumberColumn(const std::vector<SimulateRow>& rows, F field) {
  py::array_t<T> out(static_cast<py::ssize_t>(rows.size()));
  auto v = out.template mutable_unchecked<1>();
  for (size_t k = 0; k < rows.size(); ++k) v(static_cast<py::ssize_t>(k)) = field(rows[k]);
  return out;
}

py::object Simulate(const Scene& scene, int64_t turns, const std::optional<uint64_t>& seed) {
  if (turns < 1 || turns > 1000000000) throw InputError("turns: expected 1 to 1000000000, found " + std::to_string(turns));
  RequireRobots(scene);
  const SceneDef def = Seeded(scene, seed);
  const size_t codes = MakeDecoderDef(def).codes.size();
  std::vector<SimulateRow> rows;
  {
    py::gil_scoped_release release;
    RunScene(def, turns, [&](const TurnRecord& rec) {
      for (const Observation& o : rec.observations) rows.push_back(Row(def, rec, o));
    });
  }
  std::vector<std::string> robots, beacons, statuses, decoders, reasons;
  for (const SimulateRow& r : rows) {
    robots.push_back(def.robots[static_cast<size_t>(r.robot)].name);
    beacons.push_back(def.beacons[static_cast<size_t>(r.beacon)].name);
    statuses.push_back(r.status);
    decoders.push_back(r.decoder);
    reasons.push_back(r.reason);
  }
  py::list fields;
  auto text_field = [&](const char* name, const std::vector<std::string>& texts) {
    fields.append(py::make_tuple(name, "U" + std::to_string(Widest(texts))));
  };
  fields.append(py::make_tuple("turn", "i8"));
  text_field("robot", robots);
  text_field("beacon", beacons);
  text_field("status", statuses);
  const char* const angles[] = {"true_deg", "phi_r_deg", "phi_f_deg", "phi_b_deg", "phi_c_deg", "phi_w_deg",
                                "error_deg", "window_deg", "distance_m"};
  for (const char* name : angles) fields.append(py::make_tuple(name, "f8"));
  text_field("decoder", decoders);
  fields.append(py::make_tuple("bad_durations", "i8"));
  fields.append(py::make_tuple("code_hits", "i8", py::make_tuple(codes)));
  text_field("reason", reasons);
  py::module_ np = py::module_::import("numpy");
  py::object out = np.attr("zeros")(rows.size(), py::arg("dtype") = np.attr("dtype")(fields));
  out["turn"] = NumberColumn<int64_t>(rows, [](const SimulateRow& r) { return r.turn; });
  out["robot"] = TextColumn(robots);
  out["beacon"] = TextColumn(beacons);
  out["status"] = TextColumn(statuses);
  out["true_deg"] = NumberColumn<double>(rows, [](const SimulateRow& r) { return r.true_deg; });
  out["phi_r_deg"] = NumberColumn<double>(rows, [](const SimulateRow& r) { return r.phi_r_deg; });
  out["phi_f_deg"] = NumberColumn<double>(rows, [](const SimulateRow& r) { return r.phi_f_deg; });
  out["phi_b_deg"] = NumberColumn<double>(rows, [](const SimulateRow& r) { return r.phi_b_deg; });
  out["phi_c_deg"] = NumberColumn<double>(rows, [](const SimulateRow& r) { return r.phi_c_deg; });
  out["phi_w_deg"] = NumberColumn<double>(rows, [](const SimulateRow& r) { return r.phi_w_deg; });
  out["error_deg"] = NumberColumn<double>(rows, [](const SimulateRow& r) { return r.error_deg; });
  out["window_deg"] = NumberColumn<double>(rows, [](const SimulateRow& r) { return r.window_deg; });
  out["distance_m"] = NumberColumn<double>(rows, [](const SimulateRow& r) { return r.distance_m; });
  out["decoder"] = TextColumn(decoders);
  out["bad_durations"] = NumberColumn<int64_t>(rows, [](const SimulateRow& r) { return r.bad_durations; });
  py::array_t<int64_t> hits({static_cast<py::ssize_t>(rows.size()), static_cast<py::ssize_t>(codes)});
  auto h = hits.mutable_unchecked<2>();
  for (size_t k = 0; k < rows.size(); ++k) {
    const std::vector<int>& got = rows[k].code_hits;  // empty when missed
    for (size_t c = 0; c < codes; ++c)
      h(static_cast<py::ssize_t>(k), static_cast<py::ssize_t>(c)) = got.empty() ? -1 : (c < got.size() ? got[c] : 0);
  }
  out["code_hits"] = hits;
  out["reason"] = TextColumn(reasons);
  return out;
}

// ---- beams.triangulate: ToTal for 3 beacons, least squares for more, one fix per row.

// "(4, 2)": an array's shape as numpy prints it.
std::string ShapeText(const py::array& a) {
  return py::str(py::object(a.attr("shape"))).cast<std::string>();
}

py::tuple Triangulate(const py::array_t<double, py::array::c_style | py::array::forcecast>& beacons,
                      const py::array_t<double, py::array::c_style | py::array::forcecast>& bearings_deg,
                      double sigma_deg) {
  if (beacons.ndim() != 2 || beacons.shape(1) != 2 || beacons.shape(0) < 3)
    throw py::value_error("beacons: expected an (N, 2) array of x, y in metres with N >= 3, found shape " +
                          ShapeText(beacons));
  const py::ssize_t n = beacons.shape(0);
  const bool single = bearings_deg.ndim() == 1;
  if ((bearings_deg.ndim() != 1 && bearings_deg.ndim() != 2) || bearings_deg.shape(bearings_deg.ndim() - 1) != n)
    throw py::value_error("bearings_deg: expected an (M, " + std::to_string(n) + ") or (" + std::to_string(n) +
                          ",) array, one bearing per beacon in degrees, found shape " +
                          ShapeText(bearings_deg));
  if (!(sigma_deg > 0.0) || !std::isfinite(sigma_deg))
    throw py::value_error("sigma_deg: expected a positive bearing sigma in degrees, found " + std::to_string(sigma_deg));
  const py::ssize_t m = single ? 1 : bearings_deg.shape(0);
  // the beacons and the sigma are the same for every row; only the bearings change.
  std::vector<BearingObservation> obs(static_cast<size_t>(n));
  for (py::ssize_t i = 0; i < n; ++i) {
    BearingObservation& o = obs[static_cast<size_t>(i)];
    o.beacon_m = {beacons.at(i, 0), beacons.at(i, 1)};
    o.variance_rad2 = DegToRad(sigma_deg) * DegToRad(sigma_deg);
    o.beacon = static_cast<int>(i);
  }
  const double* bearing = bearings_deg.data();
  py::array_t<double> poses({m, py::ssize_t{3}});
  double* pose = poses.mutable_data();
  std::vector<std::string> statuses(static_cast<size_t>(m));
  {
    py::gil_scoped_release release;
    for (py::ssize_t row = 0; row < m; ++row) {
      for (py::ssize_t i = 0; i < n; ++i) obs[static_cast<size_t>(i)].bearing_rad = DegToRad(bearing[row * n + i]);
      const BearingFix fix = FixFromBearings(obs);
      statuses[static_cast<size_t>(row)] = fix.status;
      double* p = pose + row * 3;
      p[0] = fix.ok ? fix.pose.pos_m.x() : NAN;
      p[1] = fix.ok ? fix.pose.pos_m.y() : NAN;
      p[2] = fix.ok ? RadToDeg(fix.pose.heading_rad) : NAN;
    }
  }
  py::object status = TextColumn(statuses);
  if (single) return py::make_tuple(poses[py::int_(0)], status[py::int_(0)].attr("item")());
  return py::make_tuple(poses, status);
}

// ---- beams.precision_map: the grid of `beams map`, rows along y.

py::tuple PrecisionMapOf(const Scene& scene, std::optional<double> grid_mm) {
  PrecisionMapOptions o = PrecisionMapOptionsFrom(scene.def);
  if (grid_mm) {
    if (!(*grid_mm >= 0.1 && *grid_mm <= 1000.0))
      throw py::value_error("grid_mm: expected a cell size of 0.1 to 1000 mm, found " + std::to_string(*grid_mm));
    o.cell_m = 1e-3 * *grid_mm;
  }
  std::string why;
  if (!o.Validate(&why)) throw InputError("map options: " + why);
  if (!GridFits(scene.def.table.width_m, scene.def.table.height_m, o.cell_m, &why)) throw InputError("grid_mm: " + why);
  PrecisionMap map;
  {
    py::gil_scoped_release release;
    map = ComputePrecisionMap(scene.def, o);
  }
  py::array_t<double> values({static_cast<py::ssize_t>(map.ny), static_cast<py::ssize_t>(map.nx)});
  std::copy(map.values_mm.begin(), map.values_mm.end(), values.mutable_data());
  const double x0 = map.origin_m.x(), y0 = map.origin_m.y();
  return py::make_tuple(values, py::make_tuple(x0, x0 + map.nx * map.cell_m, y0, y0 + map.ny * map.cell_m));
}

// ---- beams.locate and beams.track: the JSON documents of the commands, as Python objects.

py::object FromJson(const std::string& text) { return py::module_::import("json").attr("loads")(text); }

py::object Locate(const Scene& scene, int64_t turns, const std::optional<uint64_t>& seed, bool summary) {
  if (turns < 1 || turns > 100000000) throw InputError("turns: expected 1 to 100000000, found " + std::to_string(turns));
  RequireRobots(scene);
  const SceneDef def = Seeded(scene, seed);
  std::string json = "[";
  {
    py::gil_scoped_release release;
    const PoseOptions options = PoseOptionsFrom(def);
    std::vector<cli::LocateCoverage> coverage(def.robots.size());
    RunScene(def, turns, [&](const TurnRecord& rec) {
      const PoseEstimate e = LocateTurn(def, rec, options);
      coverage[static_cast<size_t>(rec.robot)].Add(e, def.robots[static_cast<size_t>(rec.robot)].pose);
      if (summary) return;
      if (json.size() > 1) json += ",";
      json += cli::LocateJson(def, rec, e, static_cast<int>(TurnObservations(def, rec, 1.0).size()));
    });
    for (size_t r = 0; summary && r < coverage.size(); ++r)
      json += (r ? "," : "") + cli::LocateSummaryJson(def, r, coverage[r]);
  }
  return FromJson(json + "]");
}

py::object TrackScene(const Scene& scene, const std::optional<uint64_t>& seed, std::optional<double> duration_s) {
  RequireRobots(scene);
  const SceneDef def = Seeded(scene, seed);
  TrackOptions options;
  if (duration_s) {
    if (!(*duration_s >= 1e-3 && *duration_s <= 1e5))
      throw py::value_error("duration_s: expected 0.001 to 100000 s, found " + std::to_string(*duration_s));
    options.duration_s = *duration_s;
  }
  std::string json;
  {
    py::gil_scoped_release release;
    const TrackResult r = Track(def, options);
    if (r.ok) json = cli::TrackJson(def, r);
    else json = r.message;
  }
  if (json.empty() || json[0] != '{') throw InputError(scene.path + ": " + json);
  return FromJson(json);
}

// ---- beams.render: an image of the scene file, as `beams render` draws it.

struct Image {
  py::bytes png;
  int width_px = 0;
  int height_px = 0;
};

// the width and height a PNG's header gives.
void PngSize(const std::string& png, int* w, int* h) {
  auto be32 = [&](size_t at) {
    return static_cast<int>((static_cast<uint32_t>(static_cast<unsigned char>(png[at])) << 24) |
                            (static_cast<uint32_t>(static_cast<unsigned char>(png[at + 1])) << 16) |
                            (static_cast<uint32_t>(static_cast<unsigned char>(png[at + 2])) << 8) |
                            static_cast<uint32_t>(static_cast<unsigned char>(png[at + 3])));
  };
  if (png.size() < 24) throw cli::RuntimeFailure("render: the drawing module returned no image");
  *w = be32(16);
  *h = be32(20);
}

Image Render(const Scene& scene, const py::object& size, const std::optional<uint64_t>& seed, std::optional<int> turns,
             const std::vector<std::string>& layers, bool transparent) {
  cli::RenderCommand command;
  command.scene_path = scene.absolute_path;
  if (py::isinstance<py::str>(size)) {
    command.size = size.cast<std::string>();
  } else if (!size.is_none()) {
    const auto wh = size.cast<std::array<int, 2>>();
    command.size = std::to_string(wh[0]) + "x" + std::to_string(wh[1]);
  }
  command.seed = seed;
  command.turns = turns;
  command.layers = layers;
  command.transparent = transparent;
  const cli::DrawingModule& drawing = Drawing();
  std::string png;
  {
    py::gil_scoped_release release;
    // one image at a time: the renderer's GL context is not shared between threads.
    static std::mutex drawing_one_at_a_time;
    const std::lock_guard<std::mutex> lock(drawing_one_at_a_time);
    drawing.render_png(command, &png);
  }
  Image image;
  PngSize(png, &image.width_px, &image.height_px);
  image.png = py::bytes(png);
  return image;
}

}  // namespace

}  // namespace beams::python

PYBIND11_MODULE(beams, m) {
  using namespace beams;
  using namespace beams::python;
  m.doc() = "BeAMS workbench: scenes, simulation, triangulation, precision maps, poses, tracking and images "
            "(docs/python.md)";
  py::register_exception<cli::InputError>(m, "InputError", PyExc_ValueError);
  py::register_exception<cli::RuntimeFailure>(m, "RuntimeFailure", PyExc_RuntimeError);
  {
    const std::filesystem::path dir = ModuleFile().parent_path();
    cli::SetDrawingModuleCandidates(
        {(dir / BEAMS_PYTHON_DRAWING_BUILD_RELDIR / "libbeams_draw.so").lexically_normal().string(),
         (dir / BEAMS_PYTHON_DRAWING_INSTALL_RELDIR / "libbeams_draw.so").lexically_normal().string()});
  }

  py::class_<Scene>(m, "Scene", "a scene file as loaded (docs/scene-format.md)")
      .def_property_readonly("path", [](const Scene& s) { return s.path; })
      .def_property_readonly("name", [](const Scene& s) { return s.def.name; })
      .def_property_readonly("seed", [](const Scene& s) { return s.def.seed; })
      .def_property_readonly("table_m", [](const Scene& s) { return py::make_tuple(s.def.table.width_m, s.def.table.height_m); },
                             "(width, height) of the table in metres")
      .def_property_readonly("beacon_names", [](const Scene& s) {
        std::vector<std::string> out;
        for (const BeaconDef& b : s.def.beacons) out.push_back(b.name);
        return out;
      })
      .def_property_readonly(
          "beacons_m",
          [](const Scene& s) {
            py::array_t<double> out({static_cast<py::ssize_t>(s.def.beacons.size()), py::ssize_t{2}});
            auto v = out.mutable_unchecked<2>();
            for (size_t b = 0; b < s.def.beacons.size(); ++b) {
              v(static_cast<py::ssize_t>(b), 0) = s.def.beacons[b].pos_m.x();
              v(static_cast<py::ssize_t>(b), 1) = s.def.beacons[b].pos_m.y();
            }
            return out;
          },
          "(N, 2) beacon positions x, y in metres, table frame")
      .def_property_readonly("robot_names", [](const Scene& s) {
        std::vector<std::string> out;
        for (const RobotDef& r : s.def.robots) out.push_back(r.name);
        return out;
      })
      .def("__repr__", [](const Scene& s) {
        return "<beams.Scene '" + s.def.name + "' from " + s.path + ": " + std::to_string(s.def.beacons.size()) +
               " beacons, " + std::to_string(s.def.robots.size()) + " robots>";
      });

  m.def(
      "load_scene",
      [](const std::string& path) {
        Scene s;
        s.def = cli::LoadSceneOrThrow(path);
        s.path = path;
        s.absolute_path = std::filesystem::absolute(path).lexically_normal().string();
        return s;
      },
      py::arg("path"), "load a scene file (JSON); beams.InputError with the loader's message when it is bad");

  m.def("simulate", &Simulate, py::arg("scene"), py::arg("turns") = 10, py::arg("seed") = py::none(),
        "the sweep and the decoder per turn, robot and beacon: a numpy structured array with the fields of "
        "`beams simulate --format json` (NaN where the command writes null)");

  m.def("triangulate", &Triangulate, py::arg("beacons"), py::arg("bearings_deg"), py::arg("sigma_deg") = 0.06,
        "poses from bearings: beacons (N, 2) in metres, bearings_deg (M, N) relative to the heading, CCW; ToTal "
        "for N = 3, least squares for N > 3. Returns ((M, 3) x_m, y_m, heading_deg; (M,) status)");

  m.def("precision_map", &PrecisionMapOf, py::arg("scene"), py::arg("grid_mm") = py::none(),
        "the predicted 1-sigma semi-major axis (mm) over the table as a (ny, nx) array, row j along y, NaN where "
        "flagged; and its extent (x_min, x_max, y_min, y_max) in metres");

  m.def("locate", &Locate, py::arg("scene"), py::arg("turns") = 10, py::arg("seed") = py::none(),
        py::arg("summary") = false,
        "the pose estimate per turn and robot: the records of `beams locate --format json` as a list of dicts; "
        "summary=True: one dict per robot, how often the 1- and 2-sigma ellipses and heading intervals held the "
        "truth, measured and nominal (`beams locate --summary --format json`)");

  m.def("track", &TrackScene, py::arg("scene"), py::arg("seed") = py::none(), py::arg("duration_s") = py::none(),
        "robots on their trajectories: the document of `beams track --format json` as a dict");

  py::class_<Image>(m, "Image", "a PNG image of a scene")
      .def_readonly("png", &Image::png, "the PNG bytes")
      .def_readonly("width_px", &Image::width_px)
      .def_readonly("height_px", &Image::height_px)
      .def("_repr_png_", [](const Image& i) { return i.png; })
      .def(
          "save",
          [](const Image& i, const std::string& path) {
            cli::AtomicFile out(path);
            const std::string bytes = i.png;
            out.stream().write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
            out.Commit();
          },
          py::arg("path"), "write the PNG file (atomically)")
      .def("__repr__", [](const Image& i) {
        return "<beams.Image " + std::to_string(i.width_px) + "x" + std::to_string(i.height_px) + " PNG>";
      });

  m.def("render", &Render, py::arg("scene"), py::arg("size") = py::none(), py::kw_only(), py::arg("seed") = py::none(),
        py::arg("turns") = py::none(), py::arg("layers") = std::vector<std::string>{}, py::arg("transparent") = false,
        "the scene file drawn as `beams render` draws it; size \"WIDTHxHEIGHT\" or (width, height) in pixels, "
        "None: the scene's");
}
