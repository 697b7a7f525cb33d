// Reading and writing meshes: the choice of format by extension, the checks on the path, and the
// atomic write every output goes through. Each format is a unit of its own (obj_io, off_io,
// stl_io, ply_io, gltf_io), and the text formats share the strict scanning of text_scan.h.
//
// Writers give back exactly what they are given where the format can hold it (the shortest text
// that reads back to the same doubles, doubles in PLY; glTF holds floats) and go through
// write_file_atomic, so a failure never leaves a half-written file behind.
#include "core/mesh_io.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <string_view>

#include "core/errors.h"
#include "core/gltf_io.h"
#include "core/io_common.h"
#include "core/obj_io.h"
#include "core/off_io.h"
#include "core/ply_io.h"
#include "core/stl_io.h"
#include "core/text_scan.h"

namespace autocage {
namespace {

namespace fs = std::filesystem;

// A mesh format, named as its extension is (without the dot).
struct Format {
  const char* name;
  // Reads `data`; files it refers to (glTF's external buffers) are looked for in `folder`, or
  // refused if it is empty.
  Mesh (*parse)(std::string_view data, const std::string& name, const std::string& folder);
  std::string (*format)(const Mesh& mesh);  // null if meshes are not written in it
};

const Format kFormats[] = {
    {"obj",
     [](std::string_view d, const std::string& n, const std::string&) { return parse_obj(d, n); },
     format_obj},
    {"off",
     [](std::string_view d, const std::string& n, const std::string&) { return parse_off(d, n); },
     format_off},
    {"stl",
     [](std::string_view d, const std::string& n, const std::string&) { return parse_stl(d, n); },
     nullptr},
    {"ply",
     [](std::string_view d, const std::string& n, const std::string&) { return parse_ply(d, n); },
     [](const Mesh& m) { return format_ply(m); }},
    {"gltf",
     [](std::string_view d, const std::string& n, const std::string& folder) {
       return parse_gltf(d, GltfContainer::Json, n, folder);
     },
     [](const Mesh& m) { return format_gltf(m, GltfContainer::Json); }},
    {"glb",
     [](std::string_view d, const std::string& n, const std::string& folder) {
       return parse_gltf(d, GltfContainer::Binary, n, folder);
     },
     [](const Mesh& m) { return format_gltf(m, GltfContainer::Binary); }},
};

const Format* find_format(const std::string& name) {
  const std::string f = text::lower(name);
  for (const Format& format : kFormats) {
    if (f == format.name) return &format;
  }
  return nullptr;
}

// "obj, off, ..." (with `prefix` before each), of the formats read or of those written.
std::string format_list(bool written, const char* prefix) {
  std::string list;
  for (const Format& format : kFormats) {
    if (written && !format.format) continue;
    if (!list.empty()) list += ", ";
    (list += prefix) += format.name;
  }
  return list;
}

std::string extension_of(const std::string& path) {
  return text::lower(fs::path(path).extension().string());
}

std::string system_error_text(int error) { return std::strerror(error); }

Mesh parse_with(const Format& format, std::string_view data, const std::string& name,
                const std::string& folder) {
  if (data.empty()) throw InputError(name, "file is empty");
  return format.parse(data, name, folder);
}

}  // namespace

bool writes_mesh_extension(const std::string& path) {
  const std::string ext = extension_of(path);
  const Format* format = ext.size() > 1 ? find_format(ext.substr(1)) : nullptr;
  return format && format->format;
}

std::string written_mesh_extensions() { return format_list(true, "."); }

Mesh parse_mesh(const std::string& data, const std::string& format, const std::string& name) {
  const Format* f = find_format(format);
  if (!f)
    throw OptionError("unknown mesh format '" + format + "' (allowed: " + format_list(false, "") +
                      ")");
  return parse_with(*f, data, name, "");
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
  const Format* format = ext.size() > 1 ? find_format(ext.substr(1)) : nullptr;
  if (!format)
    throw InputError(path, "unknown mesh extension '" + fs::path(path).extension().string() +
                               "' (allowed: " + format_list(false, ".") + ")");
  const FileBytes bytes = read_file_bytes(path);
  const fs::path parent = fs::path(path).parent_path();
  return parse_with(*format, std::string_view(bytes.data.get(), bytes.size), path,
                    parent.empty() ? std::string(".") : parent.string());
}

std::string format_mesh(const Mesh& mesh, const std::string& format) {
  const Format* f = find_format(format);
  if (!f || !f->format)
    throw OptionError("cannot write '" + format + "' meshes (allowed: " + format_list(true, "") +
                      ")");
  check_writable(mesh);
  return f->format(mesh);
}

void write_mesh(const std::string& path, const Mesh& mesh) {
  const std::string ext = extension_of(path);
  const Format* format = ext.size() > 1 ? find_format(ext.substr(1)) : nullptr;
  if (!format || !format->format)
    throw OptionError(path + ": cannot write '" + fs::path(path).extension().string() +
                      "' meshes (allowed extensions: " + format_list(true, ".") + ")");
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
