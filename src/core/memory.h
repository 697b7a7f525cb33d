// Memory the program is about to fill, made resident up front.
#pragma once

#include <cstddef>

namespace autocage {

/// Asks for [data, data + bytes) in 2 MB pages and populates it in one call: a fresh 4 KB page
/// costs a fault on first touch, which on a virtual machine is dear enough that the faults of a
/// large file's buffer cost more than parsing it (bench/README.md). Both are hints to the
/// kernel, which changes nothing else; blocks under 1 MB are left alone.
void back_at_once(void* data, size_t bytes);

}  // namespace autocage
