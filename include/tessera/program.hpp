// Program: a shader compiled for every enabled SIMD target, as
// TESSERA_REGISTER_SHADER (tessera/shader_registration.hpp) produces it. A small value
// that points at static tables in the shader's translation unit; the device
// picks the table of the target it runs.
#pragma once

#include <cstddef>
#include <span>

#include "tessera/detail/contract.hpp"

namespace tessera {

class Program {
 public:
  Program() = default;
  Program(const detail::ShaderInfo* info, std::span<const detail::TargetKernels> targets)
      : info_(info), targets_(targets) {}

  bool valid() const { return info_ != nullptr && !targets_.empty(); }
  const detail::ShaderInfo& info() const { return *info_; }
  std::span<const detail::TargetKernels> targets() const { return targets_; }
  // The kernels for a Highway target bit, or nullptr when not compiled.
  const detail::TargetKernels* kernels_for(int64_t target) const {
    for (const auto& k : targets_)
      if (k.target == target) return &k;
    return nullptr;
  }

 private:
  const detail::ShaderInfo* info_ = nullptr;
  std::span<const detail::TargetKernels> targets_;
};

}  // namespace tessera
