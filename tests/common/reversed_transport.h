// tests/common/reversed_transport.h — a one-process run::Transport that computes the blocks of a
// map last first and hands them back in that order, as a distributed run may: a library map
// whose results depend on the block order (or on state shared between blocks) fails under it.
//
//   ReversedTransport t;  run::Session s({}, &t);  run::ScopedSession use(s);
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <string>

#include "swc/run/session.h"

namespace swc::testing {

class ReversedTransport final : public run::Transport {
 public:
  int rank() const override { return 0; }
  int size() const override { return 1; }
  std::string name() const override { return "reversed"; }
  void distribute(std::span<const std::uint64_t> todo,
                  const std::function<std::string(std::uint64_t)>& compute,
                  const std::function<void(std::uint64_t, std::string&&)>& done) override {
    for (auto it = todo.rbegin(); it != todo.rend(); ++it) done(*it, compute(*it));
  }
  void broadcast(std::string&) override {}
};

}  // namespace swc::testing
