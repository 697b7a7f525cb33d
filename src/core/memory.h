// Memory the program is about to fill, made resident up front.
#pragma once

#include <cstddef>

namespace autocage {

/// Asks for [data, data + bytes) in 2 MB pages and populates it in one call: a fresh 4 KB page
/// costs a fault on first touch, about 13 us on the virtual machines we measure on, so faults on
/// the 40 MB of a 1M-face OFF file and the 22 MB of its mesh took longer (0.25 s) than parsing
/// them. Both are hints to the kernel, which changes nothing else; blocks under 1 MB are left
/// alone.
void back_at_once(void* data, size_t bytes);

}  // namespace autocage
