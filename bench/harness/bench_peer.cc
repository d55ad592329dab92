#include "bench_peer.h"

#include "common.h"
#include "swc/core/error.h"
#include "swc/core/validate.h"

namespace swc::cli::bench_peer {

IntegratorOptions run_options(double t_end, double rtol, double atol) {
  IntegratorOptions o;
  o.t_end = t_end;
  o.rtol = rtol;
  o.atol = atol;
  o.record_trajectory = false;
  o.record_events = true;
  return o;
}

IntegratorOptions checked_options(long n, long cvodes_n, double cvodes_rtol, double t_end,
                                  double rtol, double atol, const std::string& out) {
  require(n >= 2, "n", static_cast<double>(n), "n >= 2");
  require(cvodes_n >= 2 && cvodes_n <= n, "cvodes-n", static_cast<double>(cvodes_n),
          "2 <= cvodes-n <= n");
  require(cvodes_rtol >= 0.0 && cvodes_rtol < 1.0, "cvodes-rtol", cvodes_rtol,
          "0 (the sweep 1e-6 .. 1e-13) or 0 < cvodes-rtol < 1");
  require(std::isfinite(t_end) && t_end > 0.0 && t_end <= 100.0, "t-end", t_end,
          "0 < t-end <= 100 [s]");
  const IntegratorOptions o = run_options(t_end, rtol, atol);
  o.validate();
  if (!out.empty()) require_outputs({{"--out", out}}, {});
  return o;
}

std::span<const CvodesConfig> cvodes_configs() {
  static constexpr CvodesConfig kConfigs[] = {
      {{CvodesMethod::Bdf, CvodesIteration::Newton}, "bdf_newton"},
      {{CvodesMethod::Adams, CvodesIteration::Newton}, "adams_newton"},
      {{CvodesMethod::Adams, CvodesIteration::FixedPoint}, "adams_fixed_point"},
  };
  return kConfigs;
}

std::span<const AtolRule> atol_rules() {
  static constexpr AtolRule kRules[] = {{1e-2, "rtol/100"}, {1.0, "rtol"}};
  return kRules;
}

std::vector<double> sweep_rtols(double cvodes_rtol) {
  if (cvodes_rtol > 0.0) return {cvodes_rtol};
  std::vector<double> r;
  for (int e = 6; e <= 13; ++e) r.push_back(std::pow(10.0, -e));
  return r;
}

std::string cvodes_name(const CvodesConfig& c, double rtol, double atol) {
  return fmt::format("cvodes_{}_rtol_{:g}_atol_{:g}", c.label, rtol, atol);
}

void print_head() {
  std::printf("%-46s %8s %6s %3s %2s %9s %11s %11s %9s %6s %10s %10s\n", "method", "atol", "n",
              "thr", "W", "wall [s]", "wall/traj", "CPU/traj", "error", "differ", "steps/traj",
              "rhs/traj");
}

void print_row(const Figure& f) {
  const double n = static_cast<double>(f.n);
  const std::string atol = f.atol_rule ? f.atol_rule->label : fmt::format("{:g}", f.atol);
  std::printf("%-46s %8s %6ld %3d %2d %9.3f %11.3e %11.3e %9.2e %6ld %10.0f %10.0f\n",
              f.name.c_str(), atol.c_str(), f.n, f.threads, f.width, f.seconds, f.per_traj(),
              f.cpu_per_traj(), f.err.max_abs, f.err.mismatched, static_cast<double>(f.steps) / n,
              static_cast<double>(f.rhs) / n);
}

Peer choose_peer(std::span<const Figure> sweep, double target) {
  SWC_CHECK(!sweep.empty(), "choose_peer: an empty sweep");
  Peer p;
  bool found = false;
  for (std::size_t i = 0; i < sweep.size(); ++i)
    if (sweep[i].matched(target) && (!found || sweep[i].per_traj() < sweep[p.index].per_traj())) {
      p.index = i;
      found = true;
    }
  p.matched = found;
  if (found) return p;
  for (std::size_t i = 1; i < sweep.size(); ++i) {
    const ErrorFigure& e = sweep[i].err;
    const ErrorFigure& b = sweep[p.index].err;
    if (e.mismatched < b.mismatched || (e.mismatched == b.mismatched && e.max_abs < b.max_abs))
      p.index = i;
  }
  return p;
}

const char* peer_rule(const Peer& p) {
  return p.matched ? "the fastest configuration whose error <= the batched error, no termination "
                     "differing"
                   : "NO configuration reaches the batched error with every termination equal: "
                     "the most accurate one (fewest terminations differing, then smallest error)";
}

PeerRatios peer_ratios(const Figure& peer, const Figure& all_cores, const Figure& one_core) {
  return {peer.per_traj() / all_cores.per_traj(), peer.per_traj() / one_core.per_traj(),
          peer.cpu_per_traj() / all_cores.cpu_per_traj() * all_cores.threads};
}

void print_peer(const Peer& p, const Figure& peer, const Figure& all_cores,
                const Figure& one_core) {
  const PeerRatios r = peer_ratios(peer, all_cores, one_core);
  std::printf(
      "\npeer at matched accuracy: %s (%s)\n"
      "  error %.2e vs batched %.2e; %.3e s per trajectory vs %.3e s (all cores), %.3e s (1 "
      "core)\n"
      "ratios of per-trajectory time: peer / batched all cores %.1fx (CPU-time x threads "
      "%.1fx), peer / batched 1 core %.1fx\n",
      peer.name.c_str(), peer_rule(p), peer.err.max_abs, all_cores.err.max_abs, peer.per_traj(),
      all_cores.per_traj(), one_core.per_traj(), r.wall_all_cores, r.cpu_all_cores, r.wall_1_core);
}

void csv_peer_rows(io::CsvWriter& w, const Peer& p, const Figure& peer, const Figure& all_cores,
                   const Figure& one_core, long n) {
  const PeerRatios r = peer_ratios(peer, all_cores, one_core);
  w.row({"peer", peer.name, peer.n, p.matched ? 1.0 : 0.0, "matched"});
  w.row({"ratio_peer_over_batched_all_cores", peer.name, n, r.wall_all_cores, "x"});
  w.row({"ratio_peer_over_batched_1_core", peer.name, n, r.wall_1_core, "x"});
  w.row({"cpu_ratio_peer_over_batched_all_cores", peer.name, n, r.cpu_all_cores, "x"});
}

const char* isa_name(int width) {
  return width == 8 ? "AVX-512" : width == 4 ? "AVX2" : "none";
}

void print_machine(int cores, int width) {
  std::printf("machine: %s, %d cores, SIMD width %d (%s); load average at start %s\n",
              bench_util::cpu_model().c_str(), cores, width, isa_name(width),
              bench_util::load_average().c_str());
}

std::string machine_provenance(int cores, int width) {
  return fmt::format("machine: {}, {} cores, SIMD width {}", bench_util::cpu_model(), cores, width);
}

void csv_rows(io::CsvWriter& w, const Figure& f, double batched_all_cores_per_traj) {
  w.row({"wall", f.name, f.n, f.seconds, "s"});
  w.row({"cpu", f.name, f.n, f.cpu_seconds, "s"});
  w.row({"per_trajectory", f.name, f.n, f.per_traj(), "s"});
  w.row({"final_state_error", f.name, f.n, f.err.max_abs, "state units"});
  w.row({"terminations_differing", f.name, f.n, static_cast<double>(f.err.mismatched), ""});
  w.row({"rtol", f.name, f.n, f.rtol, ""});
  w.row({"atol", f.name, f.n, f.atol, ""});
  if (f.atol_rule) w.row({"atol_rule", f.name, f.n, f.atol_rule->atol_over_rtol, "atol/rtol"});
  w.row({"ratio_over_batched_all_cores", f.name, f.n, f.per_traj() / batched_all_cores_per_traj,
         "x"});
}

}  // namespace swc::cli::bench_peer
