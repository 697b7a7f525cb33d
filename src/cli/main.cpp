// autocage: automatic cage generation (Kanaya et al.), from the command line.
#include <malloc.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>

#include "cli/commands.h"
#include "core/errors.h"
#include "core/memory.h"

namespace {

constexpr const char* kUsage = R"(autocage: builds a coarse closed cage around a dense triangle mesh

usage: autocage COMMAND [ARGS...]

commands:
  generate MODEL -o CAGE     run the pipeline (bounding volume, BV tree, hull, net, elastic
                             contraction) and write the cage (.obj, .off, .ply, .gltf, .glb)
  check MODEL CAGE           validate a cage against its model and print its measures
  render MODEL -o OUT.png    render a stage of the pipeline, or a given cage, with no display
  deform MODEL CAGE DEFORMED_CAGE -o OUT
                             move the model with its cage (mean value or Green coordinates)

Run 'autocage COMMAND --help' for a command's options.
Models: OBJ, OFF (also COFF), STL (binary or ASCII), PLY (ASCII or binary) and glTF
(.gltf with external or embedded buffers, .glb).
Exit codes: 0 success, 1 failure (including an invalid cage), 2 bad input or usage.
)";

// Heap that every command touches, faulted in at once (80 ms into generate on the 23k-face cow the
// heap held 7.7 MB; 16 MB was no faster than 8 there, the zeroing of unused pages costing what
// the faults saved).
constexpr size_t kPrefaultBytes = 8 << 20;

// Makes the first `bytes` of the heap resident in one call (back_at_once). On a virtual machine
// the first touch of each 4 KB page is a trap that costs about 13 us, and the start of the heap,
// below its first 2 MB boundary, gets no huge pages: generate --faces 300 on the 23k cow took
// 700-1070 page faults, most of them there (the model, its BVH), and takes 350 with this. The
// block goes back to malloc, which keeps it (M_TRIM_THRESHOLD) for what comes next. Median of 16
// alternating runs: 23k cow 0.184 -> 0.178 s, 51k fandisk 0.176 -> 0.171 s.
void prefault_heap(size_t bytes) {
  void* block = malloc(bytes);
  if (!block) return;
  autocage::back_at_once(block, bytes);
  free(block);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace autocage;
  // Two settings the runtimes read when they load, before main, so the process starts again once
  // with them set (unless the caller chose otherwise):
  // - OpenMP threads that spin while they wait for work steal the other core from whatever else
  //   the machine runs, and the contraction's short parallel loops then wait for them in turn (on
  //   a busy 2-core machine two threads took 1.8x the wall time of passive ones);
  // - malloc asks for transparent huge pages: a million-face model's arrays otherwise take about
  //   70k page faults, a tenth of the process's time on a virtual machine.
  const char* tunables = std::getenv("GLIBC_TUNABLES");
  const bool has_policy = std::getenv("OMP_WAIT_POLICY") != nullptr;
  const bool has_huge = tunables && std::strstr(tunables, "glibc.malloc.hugetlb");
  if (!has_policy || !has_huge) {
    const std::string huge = tunables && *tunables
                                 ? std::string(tunables) + ":glibc.malloc.hugetlb=1"
                                 : std::string("glibc.malloc.hugetlb=1");
    const bool set = (has_policy || setenv("OMP_WAIT_POLICY", "passive", 1) == 0) &&
                     (has_huge || setenv("GLIBC_TUNABLES", huge.c_str(), 1) == 0);
    if (set) execv("/proc/self/exe", argv);  // returns only if it failed: then carry on as we are
  }
  // Freed memory stays with malloc for the next allocation instead of going back to the system:
  // blocks up to 32 MB come from the heap rather than from their own mappings, the heap grows 32
  // MB at a time and is not trimmed. The pipeline allocates and frees arrays of the same sizes
  // over and over (per iteration, per decimation), and on a virtual machine every fresh page
  // costs a fault of about 13 microseconds. generate --faces 300 on a 23k-face model: about 2500
  // page faults and 0.24 s with the defaults, 690 and 0.22 s with these; on a 58k-face model
  // 0.30 s and 0.28 s; on a 940k-face model 0.95-1.12 s and 0.92-1.02 s, with a peak of 177 MB
  // against 202-206 MB.
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TOP_PAD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  if (argc < 2 || !std::strcmp(argv[1], "-h") || !std::strcmp(argv[1], "--help")) {
    std::fputs(kUsage, argc < 2 ? stderr : stdout);
    return argc < 2 ? 2 : 0;
  }
  prefault_heap(kPrefaultBytes);
  const std::string command = argv[1];
  const cli::Argv args(argv + 2, argv + argc);
  try {
    if (command == "generate") return cli::cmd_generate(args);
    if (command == "check") return cli::cmd_check(args);
    if (command == "render") return cli::cmd_render(args);
    if (command == "deform") return cli::cmd_deform(args);
    std::fprintf(stderr,
                 "error: unknown command '%s' (commands: generate, check, render, deform)\n",
                 command.c_str());
    return 2;
  } catch (const InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  } catch (const OptionError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "error: out of memory\n");
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
