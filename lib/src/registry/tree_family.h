// lib/src/registry/tree_family.h (private) — TreeSystem<N> with every parameter of its file: g,
// slope and mu, and the file's named parameters (io/tree_model_file.h), as a
// swc::ParametrisedSystem for the orbit tools (continuation in a leg length, a mass, ...).
//
// The flow, guards, admissibility and reset are TreeSystem<N>'s; with_parameter(name, v) reads
// the file again with name = v (io::with_tree_parameter) and validates the result.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "swc/hybrid/tree_system.h"
#include "swc/io/tree_model_file.h"

namespace swc::registry {

template <int N>
class TreeFamily {
 public:
  static constexpr int kDim = TreeSystem<N>::kDim;
  static constexpr int kMaxGuards = TreeSystem<N>::kMaxGuards;

  explicit TreeFamily(TreeRobotSpec spec) : sys_(std::move(spec)) {}

  const TreeSystem<N>& system() const { return sys_; }

  int num_guards() const { return sys_.num_guards(); }
  const GuardSpec& guard(int i) const { return sys_.guard(i); }
  template <class T>
  std::array<T, kDim> rhs(const T& t, const std::array<T, kDim>& x) const {
    return sys_.rhs(t, x);
  }
  template <class T>
  std::array<T, kMaxGuards> guards(const T& t, const std::array<T, kDim>& x) const {
    return sys_.guards(t, x);
  }
  bool admissible(int i, double t, const std::array<double, kDim>& x) const {
    return sys_.admissible(i, t, x);
  }
  template <class T>
  std::array<T, kDim> reset(int i, const T& t, const std::array<T, kDim>& x) const {
    return sys_.reset(i, t, x);
  }

  std::vector<std::string> parameter_names() const { return io::tree_parameter_names(sys_.spec()); }
  double parameter(const std::string& name) const { return io::tree_parameter(sys_.spec(), name); }
  /// A validated copy with parameter `name` = v. @throws swc::InvalidArgument.
  TreeFamily with_parameter(const std::string& name, double v) const {
    return TreeFamily(io::with_tree_parameter(sys_.spec(), name, v));
  }

 private:
  TreeSystem<N> sys_;
};

}  // namespace swc::registry
