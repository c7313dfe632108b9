#pragma once
// Shared by the libFuzzer targets (docs/fuzzing.md): the input as text, a scratch file for the
// readers that take a path, and the rule that a bad input may only end in InputError or
// ModelError (any other exception is reported as a finding by aborting).

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <typeinfo>

#include "model/common/errors.hpp"

namespace railflex::fuzz {

inline std::string text_of(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

// A file of this process in /dev/shm (or the temporary directory) with the given extension,
// rewritten with `text` at every call.
inline std::filesystem::path scratch_file(const std::string& text, const std::string& ext) {
  static const std::filesystem::path dir = [] {
    std::filesystem::path d =
        std::filesystem::exists("/dev/shm") ? "/dev/shm" : std::filesystem::temp_directory_path();
    return d;
  }();
  const auto p = dir / ("railflex-fuzz-" + std::to_string(getpid()) + ext);
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  return p;
}

// Runs f; InputError and ModelError are the expected outcomes of a bad input.
template <class F>
void expect_clean(F&& f) {
  try {
    f();
  } catch (const InputError&) {
  } catch (const ModelError&) {
  } catch (const std::exception& e) {
    std::fprintf(stderr, "railflex fuzz: unexpected %s: %s\n", typeid(e).name(), e.what());
    std::abort();
  }
}

}  // namespace railflex::fuzz
