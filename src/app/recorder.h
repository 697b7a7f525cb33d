// Recording what the view shows, a frame per new state: H.264 in MP4 or a GIF through the ffmpeg
// program (Debian's ffmpeg package), or numbered PNG files, which need nothing else and are the
// fallback where ffmpeg is missing. No window: the viewer hands it the frames it draws.
#pragma once

#include <sys/types.h>

#include <string>

#include "render/renderer.h"

namespace autocage::app {

enum class RecordFormat { Mp4, Gif, Png };

/// By the path: a folder (a name ending in '/', or one that exists) holds numbered PNG files;
/// .mp4 is H.264 video; .gif an animated GIF. Raises OptionError for anything else.
RecordFormat record_format(const std::string& path);

class Recorder {
 public:
  /// Starts a recording at `fps` frames per second (videos). Checks that the output can be
  /// written (a PNG folder is made if it does not exist) and, for a video, that ffmpeg can be
  /// found on the PATH; raises Error naming the path and the problem otherwise.
  Recorder(const std::string& path, double fps);
  /// An unfinished recording is abandoned: ffmpeg is stopped and its partial file removed.
  ~Recorder();
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  /// Adds a frame; all frames must have the first one's size. Raises IoError if encoding failed.
  void add(const render::Image& frame);
  /// Ends the recording: the video is finished and renamed into place. Returns the number of
  /// frames. Raises Error if nothing was recorded or encoding failed (nothing is left behind).
  int finish();

  int frames() const { return frames_; }
  RecordFormat format() const { return format_; }
  const std::string& path() const { return path_; }
  /// What encodes it: "ffmpeg, H.264 (libx264)", "ffmpeg, GIF" or "PNG files".
  std::string encoder() const;

 private:
  void start_ffmpeg(int width, int height);
  std::string ffmpeg_log() const;  // the last line ffmpeg wrote to its log
  void abandon();

  std::string path_, partial_, log_;
  RecordFormat format_;
  double fps_;
  int frames_ = 0, width_ = 0, height_ = 0;
  pid_t ffmpeg_ = -1;
  int pipe_ = -1;  // ffmpeg's stdin
};

}  // namespace autocage::app
