// A model's status comes from how its child ended: exit 0 is ok; exit 1 with a report whose check
// failed is invalid; exit 2 (the command's bad input) is refused; anything else (a signal, the
// timeout, exit 1 for any other reason, such as running out of memory) is crashed. The reason is
// the child's own one-line error, else what ended it.
#include "cli/batch.h"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <list>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "cli/child_process.h"
#include "cli/commands.h"
#include "core/errors.h"
#include "core/mesh_io.h"

extern char** environ;

namespace autocage::cli {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// A private folder for the children's reports and stderr, removed at the end.
class TempFolder {
 public:
  TempFolder() {
    const char* tmp = std::getenv("TMPDIR");
    std::string pattern = std::string(tmp && *tmp ? tmp : "/tmp") + "/autocage-batch.XXXXXX";
    if (!mkdtemp(pattern.data())) {
      throw IoError(pattern, "cannot make a temporary folder: " + std::string(strerror(errno)));
    }
    path_ = pattern;
  }
  ~TempFolder() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  std::string file(size_t index, const char* suffix) const {
    return path_ + "/" + std::to_string(index) + suffix;
  }

 private:
  std::string path_;
};

// The environment of the children: this one's, and when several run at once, the cores shared
// between them (unless OMP_NUM_THREADS is set). The cages do not depend on the thread count.
std::vector<std::string> child_environment(int jobs) {
  std::vector<std::string> env;
  for (char** e = environ; *e; ++e) env.emplace_back(*e);
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  if (jobs > 1 && !std::getenv("OMP_NUM_THREADS")) {
    env.push_back("OMP_NUM_THREADS=" + std::to_string(std::max(1u, cores / jobs)));
  }
  return env;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The child's last "error: ..." line, without "error: ".
std::string last_error(const std::string& stderr_text) {
  std::istringstream in(stderr_text);
  std::string line, error;
  while (std::getline(in, line)) {
    if (line.rfind("error: ", 0) == 0) error = line.substr(7);
  }
  return error;
}

std::optional<json> read_report(const std::string& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return std::nullopt;
  try {
    return json::parse(read_text(path));
  } catch (const json::exception&) {
    return std::nullopt;
  }
}

// The runs a report holds: the levels of a nested run, or the run itself.
std::vector<json> report_runs(const json& report) {
  if (report.contains("levels")) return report["levels"].get<std::vector<json>>();
  return {report};
}

json main_measures(const json& run) {
  if (!run.contains("check")) return nullptr;
  const json& m = run["check"]["measures"];
  json out = {{"valid", run["check"]["valid"]}};
  for (const char* key :
       {"vertices", "volume_ratio", "hull_volume_ratio", "hausdorff_cage_to_model",
        "mean_distance_cage_to_model", "min_angle_deg", "min_distance_relative"}) {
    out[key] = m[key];
  }
  return out;
}

// One model's line: everything but the timings comes from its report, when it wrote one. Its
// keys in this order.
nlohmann::ordered_json model_line(const std::string& model, const std::vector<std::string>& outputs,
                                  const std::optional<json>& report, bool nested) {
  json faces = nested ? json::array() : json(nullptr), measures = faces;
  json model_faces = nullptr;
  if (report) {
    const std::vector<json> runs = report_runs(*report);
    if (!runs.empty()) model_faces = runs[0]["model"]["faces"];
    for (const json& run : runs) {
      const json f = run["stages"].empty() ? json(nullptr) : run["stages"].back()["faces"];
      if (nested) {
        faces.push_back(f);
        measures.push_back(main_measures(run));
      } else {
        faces = f;
        measures = main_measures(run);
      }
    }
  }
  nlohmann::ordered_json line;
  line["path"] = model;
  line["status"] = nullptr;
  line["reason"] = nullptr;
  line["output"] = nested ? json(outputs) : json(outputs[0]);
  line["model_faces"] = model_faces;
  line["faces"] = faces;
  line["measures"] = measures;
  return line;
}

bool any_invalid(const std::optional<json>& report) {
  if (!report) return false;
  for (const json& run : report_runs(*report)) {
    if (run.contains("check") && !run["check"]["valid"].get<bool>()) return true;
  }
  return false;
}

// What a killed child may have left of a cage it was writing: write_file_atomic's temporary.
void remove_temporaries(const std::vector<std::string>& outputs) {
  for (const std::string& output : outputs) {
    const fs::path target(output);
    const std::string prefix = "." + target.filename().string().substr(0, 200) + ".tmp.";
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(target.parent_path(), ec)) {
      if (entry.path().filename().string().rfind(prefix, 0) == 0) fs::remove(entry.path(), ec);
    }
  }
}

std::string faces_text(const json& faces) {
  if (!faces.is_array()) return faces.is_null() ? "?" : faces.dump();
  std::string s;
  for (const json& f : faces) s += (s.empty() ? "" : "/") + f.dump();
  return s;
}

std::string cage_path(const std::string& model, const std::string& folder) {
  return (fs::path(folder) / (fs::path(model).stem().string() + ".obj")).string();
}

struct Running {
  size_t index;
  ChildProcess child;
  bool timed_out = false;
};

}  // namespace

std::vector<std::string> batch_outputs(const std::string& model, const std::string& folder,
                                       const std::vector<int>& budgets) {
  const std::string cage = cage_path(model, folder);
  if (budgets.size() <= 1) return {cage};
  std::vector<std::string> out;
  for (int b : budgets) out.push_back(level_path(cage, b));
  return out;
}

int run_batch(const BatchOptions& o) {
  if (o.models.empty()) throw OptionError("generate: no models given");
  std::error_code ec;
  std::string folder = o.folder;  // "DIR/" names DIR, which may exist as a file
  while (folder.size() > 1 && folder.back() == '/') folder.pop_back();
  if (fs::exists(folder, ec) && !fs::is_directory(folder, ec)) {
    throw OptionError("-o " + o.folder + ": a batch writes into a folder, and this is a file");
  }
  std::vector<std::vector<std::string>> outputs;
  std::map<std::string, size_t> owner;  // cage file -> the model that writes it
  for (size_t i = 0; i < o.models.size(); ++i) {
    outputs.push_back(batch_outputs(o.models[i], o.folder, o.budgets));
    const auto [it, fresh] = owner.emplace(outputs.back()[0], i);
    if (!fresh) {
      throw OptionError(o.models[it->second] + " and " + o.models[i] + " would both write " +
                        outputs.back()[0]);
    }
  }
  fs::create_directories(o.folder, ec);
  if (ec) throw IoError(o.folder, "cannot make the folder: " + ec.message());

  const auto t0 = std::chrono::steady_clock::now();
  const std::string self = fs::read_symlink("/proc/self/exe").string();
  const std::vector<std::string> env = child_environment(o.jobs);
  const TempFolder temp;
  const bool nested = o.budgets.size() > 1;
  const size_t n = o.models.size();
  std::vector<std::optional<nlohmann::ordered_json>> lines(n);
  std::map<std::string, int> counts;

  auto finish = [&](Running& r, const ChildExit& e) {
    const std::string& model = o.models[r.index];
    const std::optional<json> report = read_report(temp.file(r.index, ".json"));
    const std::string error = last_error(read_text(temp.file(r.index, ".err")));
    nlohmann::ordered_json line = model_line(model, outputs[r.index], report, nested);
    std::string status = "crashed", reason = error;
    if (r.timed_out) {
      char text[64];
      std::snprintf(text, sizeof text, "timed out after %g s", o.timeout);
      reason = text;
    } else if (e.code == 0) {
      status = "ok";
    } else if (e.code == 1 && any_invalid(report)) {
      status = "invalid";
    } else if (e.code == 2) {
      status = "refused";
    } else if (e.signal != 0 || error.empty()) {
      reason = describe_exit(e);
    }
    if (status != "ok") {
      line["output"] = nullptr;
      remove_temporaries(outputs[r.index]);
    }
    line["status"] = status;
    if (status != "ok") line["reason"] = reason;
    line["seconds"] = e.seconds;
    line["cpu_seconds"] = e.cpu_seconds;
    line["peak_memory_mb"] = e.peak_memory_mb;
    ++counts[status];
    std::fprintf(stderr, "[%zu/%zu] %s: %s", r.index + 1, n, model.c_str(), status.c_str());
    if (status == "ok" || status == "invalid") {
      std::fprintf(stderr, ", %s faces", faces_text(line["faces"]).c_str());
    }
    if (status != "ok") std::fprintf(stderr, ": %s", reason.c_str());
    std::fprintf(stderr, " (%.2f s)\n", e.seconds);
    lines[r.index] = std::move(line);
    if (o.report) {
      std::string text;
      for (const auto& l : lines) {
        if (l) text += l->dump() + "\n";
      }
      write_file_atomic(*o.report, text);
    }
  };

  std::list<Running> running;
  size_t next = 0;
  while (next < n || !running.empty()) {
    while (next < n && running.size() < static_cast<size_t>(o.jobs)) {
      std::vector<std::string> args = {"autocage",
                                       "generate",
                                       o.models[next],
                                       "-o",
                                       cage_path(o.models[next], o.folder),
                                       "--report",
                                       temp.file(next, ".json")};
      args.insert(args.end(), o.child_options.begin(), o.child_options.end());
      running.push_back({next, ChildProcess(self, args, env, temp.file(next, ".err"))});
      ++next;
    }
    bool ended = false;
    for (auto it = running.begin(); it != running.end();) {
      if (const std::optional<ChildExit> e = it->child.poll()) {
        finish(*it, *e);
        it = running.erase(it);
        ended = true;
        continue;
      }
      if (o.timeout > 0 && !it->timed_out && it->child.seconds() > o.timeout) {
        it->child.kill();
        it->timed_out = true;
      }
      ++it;
    }
    if (!ended) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }

  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::fprintf(stderr, "batch: %zu models, %d ok, %d invalid, %d refused, %d crashed (%.2f s)\n", n,
               counts["ok"], counts["invalid"], counts["refused"], counts["crashed"], seconds);
  return counts["ok"] == static_cast<int>(n) ? 0 : 1;
}

}  // namespace autocage::cli
