// Reading and writing meshes: the choice of format by extension, the checks on the path, and the
// atomic write every output goes through. Each format is a unit of its own (obj_io, off_io,
// stl_io), and they share the strict text scanning of text_scan.h.
//
// Writers produce the shortest text that reads back to the same doubles (std::to_chars) and go
// through write_file_atomic, so a failure never leaves a half-written file behind.
#include "core/mesh_io.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <string_view>

#include "core/errors.h"
#include "core/io_common.h"
#include "core/obj_io.h"
#include "core/off_io.h"
#include "core/stl_io.h"
#include "core/text_scan.h"

namespace autocage {
namespace {

namespace fs = std::filesystem;

std::string extension_of(const std::string& path) {
  return text::lower(fs::path(path).extension().string());
}

std::string system_error_text(int error) { return std::strerror(error); }

// parse_mesh on text that need not be a std::string.
Mesh parse_mesh_text(std::string_view data, const std::string& format, const std::string& name) {
  const std::string f = text::lower(format);
  if (f != "obj" && f != "off" && f != "stl")
    throw OptionError("unknown mesh format '" + format + "' (allowed: obj, off, stl)");
  if (data.empty()) throw InputError(name, "file is empty");
  if (f == "obj") return parse_obj(data, name);
  if (f == "off") return parse_off(data, name);
  return parse_stl(data, name);
}

}  // namespace

Mesh parse_mesh(const std::string& data, const std::string& format, const std::string& name) {
  return parse_mesh_text(data, format, name);
}

Mesh read_mesh(const std::string& path) {
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (status.type() == fs::file_type::not_found) throw InputError(path, "file does not exist");
  if (status.type() == fs::file_type::none)
    throw InputError(path, "cannot access: " + ec.message());
  if (fs::is_directory(status)) throw InputError(path, "is a directory, not a mesh file");
  // A FIFO or a device could block or never end.
  if (!fs::is_regular_file(status)) throw InputError(path, "is not a regular file");
  const std::string ext = extension_of(path);
  if (ext != ".obj" && ext != ".off" && ext != ".stl")
    throw InputError(path, "unknown mesh extension '" + fs::path(path).extension().string() +
                               "' (allowed: .obj, .off, .stl)");
  const FileBytes bytes = read_file_bytes(path);
  return parse_mesh_text(std::string_view(bytes.data.get(), bytes.size), ext.substr(1), path);
}

std::string format_mesh(const Mesh& mesh, const std::string& format) {
  const std::string f = text::lower(format);
  if (f != "obj" && f != "off")
    throw OptionError("cannot write '" + format + "' meshes (allowed: obj, off)");
  check_writable(mesh);
  return f == "obj" ? format_obj(mesh) : format_off(mesh);
}

void write_mesh(const std::string& path, const Mesh& mesh) {
  const std::string ext = extension_of(path);
  if (ext != ".obj" && ext != ".off")
    throw OptionError(path + ": cannot write '" + fs::path(path).extension().string() +
                      "' meshes (allowed extensions: .obj, .off)");
  std::string bytes;
  try {
    bytes = format_mesh(mesh, ext.substr(1));
  } catch (const Error& e) {
    throw Error(path + ": " + e.what());
  }
  write_file_atomic(path, bytes);
}

void write_file_atomic(const std::string& path, const std::string& contents) {
  const fs::path target(path);
  if (target.filename().empty()) throw IoError(path, "is not a file name");
  const fs::path folder = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) {
    throw IoError(path,
                  fs::exists(folder, ec) ? "parent is not a folder" : "folder does not exist");
  }
  if (fs::is_directory(target, ec)) throw IoError(path, "is a directory");

  // Same folder, so the rename stays on one file system and is atomic. Hidden, and the name is
  // cut so that the temporary's name stays within NAME_MAX.
  std::string stem = target.filename().string().substr(0, 200);
  std::string pattern = (folder / ("." + stem + ".tmp.XXXXXX")).string();
  const int fd = ::mkstemp(pattern.data());
  if (fd < 0)
    throw IoError(path,
                  "cannot create a temporary file in its folder: " + system_error_text(errno));
  const std::string temp = pattern;
  auto fail = [&](const std::string& what, int error) {
    ::unlink(temp.c_str());
    throw IoError(path, what + ": " + system_error_text(error));
  };

  // mkstemp creates 0600; keep the mode of the file being replaced, else the usual 0644.
  struct stat existing;
  const mode_t mode = ::stat(path.c_str(), &existing) == 0 ? (existing.st_mode & 07777) : 0644;
  if (::fchmod(fd, mode) != 0) {
    int e = errno;
    ::close(fd);
    fail("cannot set permissions", e);
  }
  size_t done = 0;
  while (done < contents.size()) {
    ssize_t n = ::write(fd, contents.data() + done, contents.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      int e = errno;
      ::close(fd);
      fail("cannot write", e);
    }
    done += static_cast<size_t>(n);
  }
  if (::fsync(fd) != 0) {
    int e = errno;
    ::close(fd);
    fail("cannot flush to disk", e);
  }
  if (::close(fd) != 0) fail("cannot close", errno);
  if (::rename(temp.c_str(), path.c_str()) != 0) fail("cannot replace", errno);
  // Make the rename itself durable; failing here leaves a correct file, so it is not an error.
  const int dir = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY);
  if (dir >= 0) {
    ::fsync(dir);
    ::close(dir);
  }
}

}  // namespace autocage
