#include "core/io_common.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "core/errors.h"
#include "core/prepare_model.h"

namespace autocage {

Mesh finish_mesh(Mesh mesh, const std::string& name) {
  if (mesh.F.empty()) {
    throw InputError(name, mesh.V.empty()
                               ? "no vertices and no faces"
                               : "no faces (" + std::to_string(mesh.V.size()) + " vertices only)");
  }
  if (!has_area(mesh))
    throw InputError(name,
                     "all " + std::to_string(mesh.F.size()) + " faces are degenerate (zero area)");
  return mesh;
}

RepeatedCorner find_repeated_corner(const int* corners, size_t count) {
  if (count < 4) return {};
  // The corners left once repeats of the one before are dropped, as positions in `corners`; on
  // the stack for the polygons of real files.
  constexpr size_t kSmall = 32;
  int small[kSmall];
  std::vector<int> large;
  if (count > kSmall) large.resize(count);
  int* kept = count > kSmall ? large.data() : small;
  size_t n = 0;
  for (size_t k = 0; k < count; ++k) {
    if (k == 0 || corners[k] != corners[k - 1]) kept[n++] = static_cast<int>(k);
  }
  while (n > 1 && corners[kept[n - 1]] == corners[kept[0]]) --n;
  // The repeat that comes first in the list, with the corner it repeats.
  if (n <= kSmall) {
    for (size_t j = 1; j < n; ++j) {
      for (size_t i = 0; i < j; ++i) {
        if (corners[kept[i]] == corners[kept[j]]) return {kept[i], kept[j]};
      }
    }
    return {};
  }
  std::stable_sort(kept, kept + n, [&](int a, int b) { return corners[a] < corners[b]; });
  RepeatedCorner first;
  for (size_t i = 0; i + 1 < n; ++i) {
    if (corners[kept[i]] == corners[kept[i + 1]] && (!first.found() || kept[i + 1] < first.second))
      first = {kept[i], kept[i + 1]};
  }
  return first;
}

std::string repeated_corner_problem(const RepeatedCorner& repeat, long vertex) {
  return "face lists vertex " + std::to_string(vertex) + " twice (corners " +
         std::to_string(repeat.first + 1) + " and " + std::to_string(repeat.second + 1) +
         "): not a simple polygon";
}

// It may still grow if the file grows while it is read.
FileBytes read_file_bytes(const std::string& path) {
  struct Descriptor {
    int fd;
    ~Descriptor() {
      if (fd >= 0) ::close(fd);
    }
  } file{::open(path.c_str(), O_RDONLY | O_CLOEXEC)};
  if (file.fd < 0) throw InputError(path, std::string("cannot open: ") + std::strerror(errno));
  struct stat info;
  if (::fstat(file.fd, &info) != 0)
    throw InputError(path, std::string("cannot read: ") + std::strerror(errno));
  // One byte more than the size, so that the read which finds the end needs no second buffer.
  size_t capacity = static_cast<size_t>(std::max<off_t>(info.st_size, 0)) + 1;
  FileBytes bytes;
  bytes.data.reset(new char[capacity]);
  back_at_once(bytes.data.get(), capacity);
  for (;;) {
    if (bytes.size == capacity) {
      capacity *= 2;
      std::unique_ptr<char[]> larger(new char[capacity]);
      std::memcpy(larger.get(), bytes.data.get(), bytes.size);
      bytes.data = std::move(larger);
    }
    const ssize_t n = ::read(file.fd, bytes.data.get() + bytes.size, capacity - bytes.size);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw InputError(path, std::string("cannot read: ") + std::strerror(errno));
    }
    if (n == 0) break;
    bytes.size += static_cast<size_t>(n);
  }
  return bytes;
}

void check_writable(const Mesh& mesh) {
  const long nv = static_cast<long>(mesh.V.size());
  for (size_t i = 0; i < mesh.V.size(); ++i) {
    if (!mesh.V[i].allFinite())
      throw Error("cannot write vertex " + std::to_string(i) + ": non-finite coordinate");
  }
  for (size_t f = 0; f < mesh.F.size(); ++f) {
    for (int v : mesh.F[f]) {
      if (v < 0 || v >= nv)
        throw Error("cannot write face " + std::to_string(f) + ": vertex index " +
                    std::to_string(v) + " out of range");
    }
  }
}

}  // namespace autocage
