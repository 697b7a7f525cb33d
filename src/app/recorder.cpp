// ffmpeg reads raw RGBA frames on its stdin (-f rawvideo) and writes to a partial file beside the
// output, renamed into place once it exits cleanly; its messages go to a log file in /tmp, whose
// last line becomes the error if it fails. H.264 wants even sides, so an odd size is padded by a
// pixel; a GIF gets a palette made from all its frames (palettegen, paletteuse).
#include "app/recorder.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <vector>

#include "core/errors.h"

extern char** environ;

namespace autocage::app {

namespace fs = std::filesystem;

namespace {

std::string lower_extension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

// The full path of `name` on the PATH, or "".
std::string find_program(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "/usr/bin:/bin";
  size_t start = 0;
  while (start <= dirs.size()) {
    const size_t end = std::min(dirs.find(':', start), dirs.size());
    const std::string candidate = dirs.substr(start, end - start) + "/" + name;
    if (end > start && ::access(candidate.c_str(), X_OK) == 0) return candidate;
    start = end + 1;
  }
  return "";
}

std::string why(int error) { return std::strerror(error); }

}  // namespace

RecordFormat record_format(const std::string& path) {
  std::error_code ec;
  if (!path.empty() && (path.back() == '/' || fs::is_directory(path, ec))) return RecordFormat::Png;
  const std::string ext = lower_extension(path);
  if (ext == ".mp4") return RecordFormat::Mp4;
  if (ext == ".gif") return RecordFormat::Gif;
  throw OptionError("record: '" + path +
                    "' must end in .mp4 (H.264) or .gif, or be a folder ending in / (PNG files)");
}

Recorder::Recorder(const std::string& path, double fps)
    : path_(path), format_(record_format(path)), fps_(fps) {
  if (!(fps >= 0.1 && fps <= 240)) {
    throw OptionError("record: " + std::to_string(fps) + " frames per second is not in 0.1..240");
  }
  if (format_ == RecordFormat::Png) {
    std::error_code ec;
    fs::create_directories(path, ec);
    if (!fs::is_directory(path, ec)) throw IoError(path, "cannot make the folder for the frames");
    if (::access(path.c_str(), W_OK) != 0) throw IoError(path, "cannot write here: " + why(errno));
    return;
  }
  if (find_program("ffmpeg").empty()) {
    throw IoError(path,
                  "ffmpeg is not on the PATH (apt-get install ffmpeg), or record into a folder: "
                  "record DIR/ writes PNG frames");
  }
  partial_ = path + ".part";
  std::FILE* f = std::fopen(partial_.c_str(), "wb");
  if (!f) throw IoError(path, "cannot write here: " + why(errno));
  std::fclose(f);
  char log[] = "/tmp/autocage-record-XXXXXX";
  const int fd = ::mkstemp(log);
  if (fd < 0) {
    std::remove(partial_.c_str());
    throw IoError(path, "cannot make a log file for ffmpeg: " + why(errno));
  }
  ::close(fd);
  log_ = log;
}

Recorder::~Recorder() { abandon(); }

std::string Recorder::encoder() const {
  switch (format_) {
    case RecordFormat::Mp4:
      return "ffmpeg, H.264 (libx264)";
    case RecordFormat::Gif:
      return "ffmpeg, GIF";
    case RecordFormat::Png:
      return "PNG files";
  }
  return "";
}

void Recorder::start_ffmpeg(int width, int height) {
  char size[32], rate[32];
  std::snprintf(size, sizeof size, "%dx%d", width, height);
  std::snprintf(rate, sizeof rate, "%g", fps_);
  std::vector<std::string> args = {
      "ffmpeg",   "-hide_banner", "-nostdin", "-loglevel", "error",      "-y", "-f", "rawvideo",
      "-pix_fmt", "rgba",         "-s",       size,        "-framerate", rate, "-i", "-"};
  if (format_ == RecordFormat::Mp4) {
    for (const char* a :
         {"-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-c:v", "libx264", "-preset", "veryfast", "-crf",
          "18", "-pix_fmt", "yuv420p", "-movflags", "+faststart", "-f", "mp4"}) {
      args.emplace_back(a);
    }
  } else {
    for (const char* a :
         {"-vf", "split[a][b];[a]palettegen=stats_mode=diff[p];[b][p]paletteuse", "-f", "gif"}) {
      args.emplace_back(a);
    }
  }
  args.push_back(partial_);
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);

  int fds[2];
  if (::pipe(fds) != 0) throw IoError(path_, "cannot open a pipe to ffmpeg: " + why(errno));
  ::fcntl(fds[1], F_SETFD, FD_CLOEXEC);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[0], 0);
  posix_spawn_file_actions_addclose(&actions, fds[0]);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, log_.c_str(), O_WRONLY | O_TRUNC, 0);
  pid_t pid = -1;
  const int failed = ::posix_spawnp(&pid, "ffmpeg", &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(fds[0]);
  if (failed != 0) {
    ::close(fds[1]);
    throw IoError(path_, "cannot start ffmpeg: " + why(failed));
  }
  // A write to an ffmpeg that died must fail with EPIPE, not end the viewer.
  std::signal(SIGPIPE, SIG_IGN);
  ffmpeg_ = pid;
  pipe_ = fds[1];
}

std::string Recorder::ffmpeg_log() const {
  std::ifstream in(log_);
  std::string line, last;
  while (std::getline(in, line)) {
    if (!line.empty()) last = line;
  }
  return last.empty() ? "no message" : last;
}

void Recorder::add(const render::Image& frame) {
  if (frames_ == 0) {
    width_ = frame.width;
    height_ = frame.height;
  } else if (frame.width != width_ || frame.height != height_) {
    throw IoError(path_, "a frame of " + std::to_string(frame.width) + "x" +
                             std::to_string(frame.height) + " in a recording of " +
                             std::to_string(width_) + "x" + std::to_string(height_));
  }
  if (format_ == RecordFormat::Png) {
    char name[32];
    std::snprintf(name, sizeof name, "frame-%05d.png", frames_ + 1);
    render::write_png((fs::path(path_) / name).string(), frame);
    ++frames_;
    return;
  }
  if (ffmpeg_ < 0) start_ffmpeg(frame.width, frame.height);
  const uint8_t* p = frame.rgba.data();
  size_t left = frame.rgba.size();
  while (left > 0) {
    const ssize_t n = ::write(pipe_, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const std::string message = "ffmpeg stopped: " + ffmpeg_log();
      abandon();
      throw IoError(path_, message);
    }
    p += n;
    left -= static_cast<size_t>(n);
  }
  ++frames_;
}

int Recorder::finish() {
  if (frames_ == 0) {
    abandon();
    throw Error("record: no new state was shown since the recording began: nothing recorded");
  }
  if (format_ == RecordFormat::Png) return frames_;
  ::close(pipe_);
  pipe_ = -1;
  int status = 0;
  while (::waitpid(ffmpeg_, &status, 0) < 0 && errno == EINTR) {
  }
  ffmpeg_ = -1;
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    const std::string message = "ffmpeg failed: " + ffmpeg_log();
    abandon();
    throw IoError(path_, message);
  }
  if (std::rename(partial_.c_str(), path_.c_str()) != 0) {
    const std::string message = "cannot put the video in place: " + why(errno);
    abandon();
    throw IoError(path_, message);
  }
  partial_.clear();
  std::remove(log_.c_str());
  log_.clear();
  return frames_;
}

void Recorder::abandon() {
  if (pipe_ >= 0) ::close(pipe_);
  pipe_ = -1;
  if (ffmpeg_ > 0) {
    ::kill(ffmpeg_, SIGTERM);
    int status = 0;
    while (::waitpid(ffmpeg_, &status, 0) < 0 && errno == EINTR) {
    }
  }
  ffmpeg_ = -1;
  if (!partial_.empty()) std::remove(partial_.c_str());
  partial_.clear();
  if (!log_.empty()) std::remove(log_.c_str());
  log_.clear();
}

}  // namespace autocage::app
