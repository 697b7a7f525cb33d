// What the viewer's tests share: the default model, a script's parse error, and requests to the
// pipeline worker waited for.
#pragma once

#include <gtest/gtest.h>

#include <chrono>
#include <cstdint>
#include <string>
#include <thread>

#include "app/script.h"
#include "app/worker.h"
#include "core/errors.h"

namespace autocage::app::test {

inline const std::string kBunny = std::string(AUTOCAGE_ASSETS) + "/bunny.obj";

/// The message of the OptionError that parsing `text` (as demo.txt) raises ("" if it parses).
inline std::string parse_error(const std::string& text) {
  try {
    parse_script(text, "demo.txt");
  } catch (const OptionError& e) {
    return e.what();
  }
  return "";
}

/// Waits (at most two minutes: the machine may be loaded) until the request with `ticket` is
/// done; returns the snapshot then.
inline Snapshot wait_for(const Worker& worker, uint64_t ticket) {
  using namespace std::chrono_literals;
  const auto deadline = std::chrono::steady_clock::now() + 120s;
  for (;;) {
    Snapshot s = worker.snapshot();
    if (s.done_ticket >= ticket) return s;
    if (std::chrono::steady_clock::now() > deadline) {
      ADD_FAILURE() << "request " << ticket << " did not finish";
      return s;
    }
    std::this_thread::sleep_for(2ms);
  }
}

inline Request make(Request::Kind kind) {
  Request r;
  r.kind = kind;
  return r;
}

inline Request open_request(const std::string& path) {
  Request r = make(Request::Kind::Open);
  r.path = path;
  return r;
}

}  // namespace autocage::app::test
