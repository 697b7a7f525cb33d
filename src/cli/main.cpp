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

// Heap that every command touches, faulted in at once: about what a run holds before its large
// arrays, beyond which zeroing unused pages costs what the faults save (bench/README.md).
constexpr size_t kPrefaultBytes = 8 << 20;

// Makes the first `bytes` of the heap resident in one call (back_at_once). On a virtual machine
// the first touch of each 4 KB page is a trap, and the start of the heap, below its first 2 MB
// boundary, gets no huge pages: most of a run's page faults were there (the model, its BVH). The
// block goes back to malloc, which keeps it (M_TRIM_THRESHOLD) for what comes next.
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
  // with them set (unless the caller chose otherwise; bench/README.md says why):
  // - OpenMP threads that spin while they wait for work steal the other core from whatever else
  //   the machine runs, and the contraction's short parallel loops then wait for them in turn;
  // - malloc asks for transparent huge pages: a million-face model's arrays otherwise take tens
  //   of thousands of page faults.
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
  // costs a fault.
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
