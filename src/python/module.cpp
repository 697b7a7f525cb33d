// The extension of the Python package `autocage` (autocage._autocage): the command line's
// generate, check and deform, and the mesh readers and writers, on NumPy arrays. A thin front end:
// it converts and checks the arrays (python/arrays.h), turns keyword arguments into the option
// table's values (core/options.h), and releases the GIL while the core computes. Errors keep the
// core's one-line messages: bad input and bad options raise ValueError, files that cannot be
// written OSError.
#include <pybind11/pybind11.h>
#include <pybind11/stl/filesystem.h>

#include <map>
#include <optional>
#include <string>

#include "core/check.h"
#include "core/coordinates.h"
#include "core/errors.h"
#include "core/mesh_io.h"
#include "core/nested.h"
#include "core/prepare_model.h"
#include "core/options.h"
#include "python/arrays.h"
#include "python/generate_cage.h"

namespace autocage::python {

namespace py = pybind11;

namespace {

// An option's value as the command line would spell it: a bool as on/off, a number as the
// shortest text that reads back to it, a string as it is.
std::string option_text(const std::string& name, const py::handle& value) {
  const py::module_ numpy = py::module_::import("numpy");
  if (PyBool_Check(value.ptr()) || py::isinstance(value, numpy.attr("bool_"))) {
    return value.cast<bool>() ? "on" : "off";
  }
  if (py::isinstance<py::str>(value)) return value.cast<std::string>();
  if (PyIndex_Check(value.ptr())) {
    return py::str(py::reinterpret_steal<py::object>(PyNumber_Index(value.ptr())));
  }
  if (PyFloat_Check(value.ptr()) || py::isinstance(value, numpy.attr("floating"))) {
    return py::repr(py::float_(value.cast<double>()));
  }
  throw OptionError(name + ": expected a number, a string or a boolean");
}

// A list of face budgets: a sequence (list, tuple, 1-d array) rather than one number.
bool is_budget_list(const py::handle& faces) {
  return !faces.is_none() && !py::isinstance<py::str>(faces) && !py::isinstance<py::bytes>(faces) &&
         py::isinstance<py::sequence>(faces);
}

// faces=[1000, 300, 100] as the command line's --faces 1000,300,100, checked by the same rules.
std::vector<int> face_budgets(const py::handle& faces) {
  std::string text;
  for (const py::handle& budget : py::reinterpret_borrow<py::sequence>(faces)) {
    text += (text.empty() ? "" : ",") + option_text("faces", budget);
  }
  if (text.empty()) throw OptionError("faces: an empty list of budgets");
  return parse_face_budgets(text);
}

// Keyword arguments to pipeline options: shell_cell=0.02 or **{"shell-cell": 0.02}. A list of
// face budgets is left to the caller (face_budgets()).
PipelineOptions pipeline_options(const py::handle& faces, const py::kwargs& kwargs) {
  PipelineOptions options;
  options.watched = false;  // as the command line's generate: nobody sees the steps
  std::map<std::string, std::string> given;  // option -> the keyword that set it
  auto set = [&](const std::string& keyword, const py::handle& value) {
    std::string name = keyword;
    for (char& c : name) c = c == '_' ? '-' : c;
    if (auto [it, fresh] = given.emplace(name, keyword); !fresh) {
      throw OptionError(name + ": given twice (as " + it->second + " and " + keyword + ")");
    }
    set_option(options, name, option_text(name, value));
  };
  if (!faces.is_none() && !is_budget_list(faces)) set("faces", faces);
  for (const auto& [keyword, value] : kwargs) set(py::str(keyword), value);
  validate_options(options);
  return options;
}

py::object to_python(const nlohmann::json& json) {
  return py::module_::import("json").attr("loads")(json.dump());
}

CoordinateType parse_coords(const std::string& text) {
  if (text == "mvc") return CoordinateType::MeanValue;
  if (text == "green") return CoordinateType::Green;
  throw OptionError("coords: expected mvc or green, got '" + text + "'");
}

// Raised by generate() when the cage fails its check, with what it made.
py::object& cage_error() {
  static py::object type;
  return type;
}

// Ctrl-C stops a run between two steps; asked from the thread that runs it, GIL released.
bool keep_going() {
  py::gil_scoped_acquire acquire;
  return PyErr_CheckSignals() == 0;
}

py::tuple cage_tuple(const GeneratedCage& cage) {
  return py::make_tuple(from_points(cage.cage.V), from_faces(cage.cage.F), to_python(cage.report));
}

// Raises CageError for `failed` (cage_tuple() of the cage that failed), with `levels` if given.
[[noreturn]] void raise_cage_error(const std::string& message, const py::tuple& failed,
                                   const py::object& levels = py::none()) {
  py::object error = cage_error()(message);
  error.attr("cage") = py::make_tuple(failed[0], failed[1]);
  error.attr("report") = failed[2];
  if (!levels.is_none()) error.attr("levels") = levels;
  PyErr_SetObject(cage_error().ptr(), error.ptr());
  throw py::error_already_set();
}

// faces=[...]: the nested cages, one (CV, CF, report) per level, finest first.
py::list generate_nested(Mesh model, const PipelineOptions& options,
                         const std::vector<int>& budgets) {
  std::vector<GeneratedCage> levels;
  {
    py::gil_scoped_release release;
    try {
      levels = generate_nested_cages(std::move(model), options, budgets, keep_going);
    } catch (const InputError& e) {
      throw InputError("V, F", e.what());
    }
  }
  py::list result;
  for (const GeneratedCage& level : levels) {
    if (!level.finished) throw py::error_already_set();
    result.append(cage_tuple(level));
  }
  const GeneratedCage& last = levels.back();
  if (!last.valid) {
    const size_t i = levels.size() - 1;
    raise_cage_error("the cage of level " + std::to_string(i + 1) + " (" +
                         std::to_string(budgets[i]) + " faces) is not valid around " +
                         (i == 0 ? std::string("the model") : "level " + std::to_string(i)) +
                         ": " + last.reason,
                     result[i], result);
  }
  return result;
}

py::object generate(const py::object& V, const py::object& F, const py::object& faces,
                    const py::kwargs& kwargs) {
  const PipelineOptions options = pipeline_options(faces, kwargs);
  const std::optional<std::vector<int>> budgets =
      is_budget_list(faces) ? std::optional(face_budgets(faces)) : std::nullopt;
  Mesh model = to_mesh(V, F, "V", "F");
  if (budgets) return generate_nested(std::move(model), options, *budgets);
  GeneratedCage out;
  {
    py::gil_scoped_release release;
    try {
      out = generate_cage(std::move(model), options, keep_going);
    } catch (const InputError& e) {
      throw InputError("V, F", e.what());
    }
  }
  if (!out.finished) throw py::error_already_set();
  const py::tuple result = cage_tuple(out);
  if (!out.valid) raise_cage_error("the cage is not valid: " + out.reason, result);
  return result;
}

py::object check(const py::object& V, const py::object& F, const py::object& CV,
                 const py::object& CF, const py::object& clearance, const py::object& samples,
                 const py::object& cage_samples, const py::object& seed) {
  // The ranges of `autocage check`'s flags.
  CheckOptions options;
  options.clearance = parse_number("clearance", option_text("clearance", clearance), 0, 1);
  options.surface_samples = parse_whole("samples", option_text("samples", samples), 0, 100000000);
  options.cage_samples =
      parse_whole("cage_samples", option_text("cage_samples", cage_samples), 0, 100000000);
  options.seed =
      static_cast<uint32_t>(parse_whole("seed", option_text("seed", seed), 0, 2147483647));
  const Mesh model = to_mesh(V, F, "V", "F");
  const Mesh cage = to_mesh(CV, CF, "CV", "CF");
  CageCheck result;
  {
    py::gil_scoped_release release;
    result = check_cage(model, cage, options);
  }
  return to_python(check_to_json(result));
}

// Points bound to a rest cage (bind()); deform() moves them with the cage. Bound and moved in the
// cage's frame (prepare_model.h), as the command line's deform does, so both give the same points.
class Binding {
 public:
  Binding(const py::object& V, const py::object& CV, const py::object& CF,
          const std::string& coords) {
    const CoordinateType type = parse_coords(coords);
    std::vector<Vec3> points = to_points(V, "V");
    cage_ = to_mesh(CV, CF, "CV", "CF");
    py::gil_scoped_release release;
    frame_ = model_frame(bounding_box(cage_.V));
    for (Vec3& p : points) p = frame_.to_frame(p);
    binding_ = bind_to_cage(points, frame_.to_frame(cage_), type);
  }

  py::array_t<double> deform(const py::object& CV2) {
    std::vector<Vec3> cage_vertices = to_points(CV2, "CV2");
    {
      py::gil_scoped_release release;
      for (Vec3& p : cage_vertices) p = frame_.to_frame(p);
      deform_into(binding_, cage_vertices, moved_);
      for (Vec3& p : moved_) p = frame_.to_model(p);
    }
    return from_points(moved_);
  }

  std::string coords() const { return coordinate_type_name(binding_.type); }
  int points() const { return binding_.num_points(); }
  py::tuple cage() const { return py::make_tuple(from_points(cage_.V), from_faces(cage_.F)); }

 private:
  Mesh cage_;  // as given
  ModelFrame frame_;
  CageBinding binding_;
  std::vector<Vec3> moved_;
};

py::tuple load(const std::filesystem::path& path) {
  Mesh mesh;
  {
    py::gil_scoped_release release;
    mesh = read_mesh(path.string());
  }
  return py::make_tuple(from_points(mesh.V), from_faces(mesh.F));
}

void save(const std::filesystem::path& path, const py::object& V, const py::object& F) {
  const Mesh mesh = to_mesh(V, F, "V", "F");
  py::gil_scoped_release release;
  write_mesh(path.string(), mesh);
}

py::list option_table() {
  py::list table;
  for (const OptionInfo& o : option_list()) {
    py::dict entry;
    entry["name"] = o.name;
    entry["allowed"] = o.allowed;
    entry["help"] = o.help;
    entry["default"] = get_option(PipelineOptions{}, o.name);
    table.append(entry);
  }
  return table;
}

}  // namespace

}  // namespace autocage::python

PYBIND11_MODULE(_autocage, m) {
  using namespace autocage;
  using namespace autocage::python;
  m.doc() = "The extension of the autocage package: see autocage.__doc__.";
  m.attr("__version__") = AUTOCAGE_VERSION;

  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const OptionError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const IoError& e) {
      PyErr_SetString(PyExc_OSError, e.what());
    } catch (const Error& e) {
      PyErr_SetString(PyExc_RuntimeError, e.what());
    }
  });
  cage_error() = py::reinterpret_steal<py::object>(
      PyErr_NewExceptionWithDoc("autocage.CageError",
                                "generate() made a cage that fails its check. Attributes: cage "
                                "(CV, CF) and report (its report, with the check); with a list "
                                "of budgets also levels, every (CV, CF, report) made.",
                                PyExc_RuntimeError, nullptr));
  m.attr("CageError") = cage_error();

  m.def("generate", &generate, py::arg("V"), py::arg("F"), py::kw_only(),
        py::arg("faces") = py::none(),
        R"(Builds a cage around the model (V, F), as `autocage generate` does.

Returns (CV, CF, report): the cage's #CV x 3 float64 positions and #CF x 3 int32 faces, and the
report `generate --report` writes (every parameter, every stage, the check under "check").
faces: the face budget (None: the option's default), or a list of budgets, strictly decreasing
(faces=[1000, 300, 100], as --faces 1000,300,100): nested cages, each made around the one before
it and checked against it; then a list of one (CV, CF, report) per level, finest first, each
report with "level", "budget" and "around". Any option of `autocage generate --help`
goes as a keyword, '-' written '_' (shell_cell=0.02) or with its own name (**{"shell-cell": 0.02});
option_list() lists them. validate=False skips the check (--no-check); measure=True also measures
the cage's distances to the model (--measure). Raises ValueError for bad arrays or options, CageError
if the cage fails its check (with a list of budgets: the first level that does; its levels
attribute holds every level made, that one last).)");
  m.def("check", &check, py::arg("V"), py::arg("F"), py::arg("CV"), py::arg("CF"), py::kw_only(),
        py::arg("clearance") = 0.0, py::arg("samples") = 4096, py::arg("cage_samples") = 4096,
        py::arg("seed") = 1,
        R"(Validates the cage (CV, CF) against the model (V, F), as `autocage check --json` does.

Returns the check as a dict: "valid", "reason", "checks", "counts", "measures", "time".
clearance: contact distance relative to the model's bbox diagonal, in [0, 1]; samples: model
surface points tested; cage_samples: pieces of the cage for its mean distance; seed: of the
samples.)");
  py::class_<Binding>(m, "Binding", "Points bound to a rest cage (see bind()).")
      .def("deform", &Binding::deform, py::arg("CV2"),
           "The bound points (#V x 3) moved by the cage's vertices at CV2 (#CV x 3, the rest "
           "cage's faces).")
      .def_property_readonly("coords", &Binding::coords, "\"mvc\" or \"green\"")
      .def_property_readonly("points", &Binding::points, "how many points are bound")
      .def_property_readonly("cage", &Binding::cage, "the rest cage (CV, CF)");
  m.def(
      "bind",
      [](const py::object& V, const py::object& CV, const py::object& CF,
         const std::string& coords) { return Binding(V, CV, CF, coords); },
      py::arg("V"), py::arg("CV"), py::arg("CF"), py::kw_only(), py::arg("coords") = "mvc",
      R"(Binds the #V x 3 points V to the closed cage (CV, CF).

coords: "mvc" (mean value coordinates: reproduce every affine map of the cage) or "green" (Green
coordinates: reproduce similarities). Returns a Binding; its deform(CV2) moves the points.)");
  m.def("load", &load, py::arg("path"),
        "Reads an OBJ, OFF or STL mesh as (V, F), as the command line does. ValueError for a "
        "file it cannot use.");
  m.def("save", &save, py::arg("path"), py::arg("V"), py::arg("F"),
        "Writes (V, F) as OBJ or OFF (by extension), atomically.");
  m.def("option_list", &option_table,
        "generate()'s options: a list of dicts with name, allowed, help and default.");
}
