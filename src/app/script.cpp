// The --script parser. Everything that can be checked without running is checked here, so that a
// typo on line 40 fails at once (exit code 2) rather than after a minute of contraction.
#include "app/script.h"

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <tuple>

#include "app/recorder.h"
#include "app/teach.h"
#include "core/errors.h"
#include "core/mesh_io.h"
#include "core/options.h"
#include "render/renderer.h"
#include "render/scene.h"

namespace autocage::app {

namespace {

// Whitespace-separated words; "double quotes" group words; '#' outside quotes ends the line.
std::vector<std::string> split_words(const std::string& line) {
  std::vector<std::string> words;
  std::string word;
  bool quoted = false, has_word = false;
  for (char c : line) {
    if (quoted) {
      if (c == '"') {
        quoted = false;
      } else {
        word += c;
      }
    } else if (c == '"') {
      quoted = has_word = true;
    } else if (c == '#') {
      break;
    } else if (c == ' ' || c == '\t' || c == '\r') {
      if (has_word) words.push_back(word);
      word.clear();
      has_word = false;
    } else {
      word += c;
      has_word = true;
    }
  }
  if (quoted) throw OptionError("unterminated quote");
  if (has_word) words.push_back(word);
  return words;
}

int parse_count(const std::string& text) {
  size_t used = 0;
  long v = 0;
  try {
    v = std::stol(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size() || v < 0 || v > 1000000) {
    throw OptionError("'" + text + "' is not a count (0 to 1000000)");
  }
  return static_cast<int>(v);
}

double parse_number(const std::string& text) {
  size_t used = 0;
  double v = 0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size() || !std::isfinite(v)) {
    throw OptionError("'" + text + "' is not a finite number");
  }
  return v;
}

struct Syntax {
  CommandKind kind;
  size_t min_args, max_args;
  const char* usage;
};

const std::map<std::string, Syntax>& syntax_table() {
  static const std::map<std::string, Syntax> table = {
      {"open", {CommandKind::Open, 1, 1, "open PATH"}},
      {"set", {CommandKind::Set, 2, 2, "set OPTION VALUE"}},
      {"run-to", {CommandKind::RunTo, 1, 1, "run-to STAGE"}},
      {"step", {CommandKind::Step, 0, 1, "step [N]"}},
      {"back", {CommandKind::Back, 0, 1, "back [N]"}},
      {"seek", {CommandKind::Seek, 1, 1, "seek I"}},
      {"play", {CommandKind::Play, 0, 0, "play"}},
      {"pause", {CommandKind::Pause, 0, 0, "pause"}},
      {"wait-frames", {CommandKind::WaitFrames, 1, 1, "wait-frames N"}},
      {"show", {CommandKind::Show, 2, 2, "show LAYER on|off"}},
      {"view", {CommandKind::View, 1, 1, "view NAME"}},
      {"screenshot", {CommandKind::Screenshot, 1, 1, "screenshot PATH [--ui] [--size WxH]"}},
      {"export", {CommandKind::Export, 1, 1, "export PATH"}},
      {"expect-model", {CommandKind::ExpectModel, 1, 1, "expect-model NAME"}},
      {"expect-stage", {CommandKind::ExpectStage, 1, 1, "expect-stage STAGE"}},
      {"quit", {CommandKind::Quit, 0, 0, "quit"}},
      {"bind", {CommandKind::Bind, 1, 1, "bind mvc|green"}},
      {"select", {CommandKind::Select, 1, 1000000, "select I [J ...] | select none"}},
      {"move", {CommandKind::Move, 3, 3, "move DX DY DZ"}},
      {"undo", {CommandKind::Undo, 0, 0, "undo"}},
      {"reset-deform", {CommandKind::ResetDeform, 0, 0, "reset-deform"}},
      {"export-deformed", {CommandKind::ExportDeformed, 1, 1, "export-deformed PATH"}},
      {"measure-fps", {CommandKind::MeasureFps, 1, 2, "measure-fps FRAMES [PATH]"}},
      {"expect-fps", {CommandKind::ExpectFps, 1, 1, "expect-fps MIN"}},
      {"pick", {CommandKind::Pick, 1, 1, "pick I | pick none"}},
      {"overlay", {CommandKind::Overlay, 2, 3, "overlay NAME on|off [DEPTH]"}},
      {"record",
       {CommandKind::Record, 1, 1, "record PATH [--fps N] [--size WxH] [--ui] | record stop"}},
      {"figure", {CommandKind::Figure, 1, 1, "figure PATH [--size WxH]"}},
  };
  return table;
}

std::string lower_extension(const std::string& path) {
  const size_t dot = path.find_last_of('.');
  const size_t slash = path.find_last_of('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string ext = path.substr(dot + 1);
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

// "1024x768" -> {1024, 768}, each side 1 to render::kMaxImageSize.
std::pair<int, int> parse_size(const std::string& text) {
  const size_t x = text.find_first_of("xX");
  if (x != std::string::npos) {
    try {
      const int w = parse_count(text.substr(0, x)), h = parse_count(text.substr(x + 1));
      if (w >= 1 && h >= 1 && w <= render::kMaxImageSize && h <= render::kMaxImageSize) {
        return {w, h};
      }
    } catch (const OptionError&) {
    }
  }
  throw OptionError("--size: '" + text + "' is not WIDTHxHEIGHT with sides 1 to " +
                    std::to_string(render::kMaxImageSize));
}

// Takes the flags a command allows out of its words: --ui, --size WxH, --fps N.
void take_flags(ScriptCommand& cmd, const std::string& name, bool ui, bool size, bool fps) {
  std::vector<std::string> rest;
  for (size_t i = 0; i < cmd.args.size(); ++i) {
    const std::string& a = cmd.args[i];
    const bool valued = (a == "--size" && size) || (a == "--fps" && fps);
    if (a == "--ui" && ui) {
      cmd.on = true;
    } else if (valued) {
      if (i + 1 >= cmd.args.size()) throw OptionError(name + ": " + a + " needs a value");
      const std::string& value = cmd.args[++i];
      if (a == "--size") {
        std::tie(cmd.width, cmd.height) = parse_size(value);
      } else {
        cmd.number = parse_number(value);
        if (!(cmd.number >= 0.1 && cmd.number <= 240)) {
          throw OptionError(name + ": --fps " + value + " is not in 0.1..240");
        }
      }
    } else if (a.rfind("--", 0) == 0) {
      throw OptionError(name + ": unknown flag '" + a + "'");
    } else {
      rest.push_back(a);
    }
  }
  cmd.args = rest;
}

ScriptCommand parse_command(std::vector<std::string> words) {
  ScriptCommand cmd;
  if (words[0] == "expect-error") {
    words.erase(words.begin());
    if (words.empty()) throw OptionError("expect-error needs a command: expect-error COMMAND");
    if (words[0] == "expect-error") throw OptionError("expect-error cannot wrap expect-error");
    cmd.expect_error = true;
  }
  const auto it = syntax_table().find(words[0]);
  if (it == syntax_table().end()) {
    std::string list;
    for (const auto& entry : syntax_table()) list += (list.empty() ? "" : ", ") + entry.first;
    throw OptionError("unknown command '" + words[0] + "' (commands: " + list + ", expect-error)");
  }
  const Syntax& syntax = it->second;
  cmd.kind = syntax.kind;
  cmd.args.assign(words.begin() + 1, words.end());
  if (cmd.kind == CommandKind::Screenshot) take_flags(cmd, words[0], true, true, false);
  if (cmd.kind == CommandKind::Figure) take_flags(cmd, words[0], false, true, false);
  if (cmd.kind == CommandKind::Record) {
    cmd.number = 10;
    take_flags(cmd, words[0], true, true, true);
  }
  if (cmd.args.size() < syntax.min_args || cmd.args.size() > syntax.max_args) {
    throw OptionError(words[0] + " takes " +
                      (syntax.max_args == 0 ? std::string("no arguments") : "arguments") + ": " +
                      syntax.usage);
  }

  switch (cmd.kind) {
    case CommandKind::Set: {
      PipelineOptions scratch;  // checks the name and the value now
      set_option(scratch, cmd.args[0], cmd.args[1]);
      break;
    }
    case CommandKind::RunTo:
    case CommandKind::ExpectStage:
      cmd.stage = parse_stage(cmd.args[0]);
      break;
    case CommandKind::Step:
    case CommandKind::Back:
      if (!cmd.args.empty()) cmd.count = parse_count(cmd.args[0]);
      break;
    case CommandKind::WaitFrames:
    case CommandKind::Seek:
      cmd.count = parse_count(cmd.args[0]);
      break;
    case CommandKind::Show:
      render::parse_layer(cmd.args[0]);
      if (cmd.args[1] != "on" && cmd.args[1] != "off") {
        throw OptionError("show: '" + cmd.args[1] + "' is not on or off");
      }
      cmd.on = cmd.args[1] == "on";
      break;
    case CommandKind::Screenshot:
      if (lower_extension(cmd.args[0]) != "png") {
        throw OptionError("screenshot: '" + cmd.args[0] + "' must end in .png");
      }
      break;
    case CommandKind::Export: {
      const std::string ext = lower_extension(cmd.args[0]);
      if (ext != "json" && !writes_mesh_extension(cmd.args[0])) {
        throw OptionError("export: '" + cmd.args[0] + "' must end in " +
                          written_mesh_extensions() + " (the cage) or .json (the report)");
      }
      break;
    }
    case CommandKind::Bind:
      if (cmd.args[0] != "mvc" && cmd.args[0] != "green") {
        throw OptionError("bind: '" + cmd.args[0] + "' is not mvc or green");
      }
      cmd.green = cmd.args[0] == "green";
      break;
    case CommandKind::Select:
      if (cmd.args.size() == 1 && cmd.args[0] == "none") break;
      for (const std::string& word : cmd.args) cmd.indices.push_back(parse_count(word));
      break;
    case CommandKind::Move:
      for (int k = 0; k < 3; ++k) cmd.vector[k] = parse_number(cmd.args[k]);
      break;
    case CommandKind::ExportDeformed: {
      if (!writes_mesh_extension(cmd.args[0])) {
        throw OptionError("export-deformed: '" + cmd.args[0] + "' must end in " +
                          written_mesh_extensions());
      }
      break;
    }
    case CommandKind::MeasureFps:
      cmd.count = parse_count(cmd.args[0]);
      if (cmd.count < 1) throw OptionError("measure-fps: needs at least 1 frame");
      if (cmd.args.size() > 1 && lower_extension(cmd.args[1]) != "json") {
        throw OptionError("measure-fps: '" + cmd.args[1] + "' must end in .json");
      }
      break;
    case CommandKind::Pick:
      cmd.count = cmd.args[0] == "none" ? -1 : parse_count(cmd.args[0]);
      break;
    case CommandKind::Overlay:
      cmd.overlay = static_cast<int>(parse_overlay(cmd.args[0]));
      if (cmd.args[1] != "on" && cmd.args[1] != "off") {
        throw OptionError("overlay: '" + cmd.args[1] + "' is not on or off");
      }
      cmd.on = cmd.args[1] == "on";
      cmd.count = -1;
      if (cmd.args.size() > 2) {
        if (static_cast<Overlay>(cmd.overlay) != Overlay::TreeDepth) {
          throw OptionError("overlay: only tree-depth takes a depth");
        }
        cmd.count = parse_count(cmd.args[2]);
      }
      break;
    case CommandKind::Record:
      if (cmd.args[0] == "stop") {
        cmd.count = 0;
      } else {
        record_format(cmd.args[0]);  // checks the extension now
      }
      break;
    case CommandKind::Figure:
      if (lower_extension(cmd.args[0]) != "png") {
        throw OptionError("figure: '" + cmd.args[0] + "' must end in .png");
      }
      if (cmd.width == 0) std::tie(cmd.width, cmd.height) = std::make_pair(1800, 1200);
      if (cmd.width < 96 || cmd.height < 64) {
        throw OptionError("figure: --size must be at least 96x64");
      }
      break;
    case CommandKind::ExpectFps:
      cmd.number = parse_number(cmd.args[0]);
      if (cmd.number <= 0) throw OptionError("expect-fps: '" + cmd.args[0] + "' is not positive");
      break;
    default:
      break;
  }
  return cmd;
}

}  // namespace

Script parse_script(const std::string& text, const std::string& file) {
  Script script;
  script.file = file;
  std::istringstream in(text);
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    try {
      std::vector<std::string> words = split_words(line);
      if (words.empty()) continue;
      ScriptCommand cmd = parse_command(std::move(words));
      cmd.line = number;
      script.commands.push_back(std::move(cmd));
    } catch (const Error& e) {
      throw OptionError(file + ":" + std::to_string(number) + ": " + e.what());
    }
  }
  return script;
}

Script read_script(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path, "cannot read the script");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_script(text.str(), path);
}

std::string script_error(const Script& script, const ScriptCommand& command,
                         const std::string& message) {
  return script.file + ":" + std::to_string(command.line) + ": " + message;
}

}  // namespace autocage::app
