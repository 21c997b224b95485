#pragma once
#include <chrono>

namespace lightpaint {

/// A duration in seconds, fractional: the live layer's options take it (a caller writes
/// `std::chrono::milliseconds(25)`, `2s` or `Seconds(0.025)`, and cannot pass milliseconds where
/// seconds are meant). Timestamps and measured figures stay plain numbers with the unit in
/// their names (`host_s`, `ready_ms`).
using Seconds = std::chrono::duration<double>;

}  // namespace lightpaint
