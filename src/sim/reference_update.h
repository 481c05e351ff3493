// Reference-frame update, "flow" (docs/method.md "Plasticity and flow"): the deformed state of a
// body becomes its rest state, x_i <- x_i + u_i, u_i <- 0, and everything that depends on the
// rest state is rebuilt through rest_state.h (neighbours, r_bar, h, A^-1, weight scales,
// reverse adjacency). Masses stay fixed; volumes follow the deformation (v_i <- det F_i v_i).
//
// Whole bodies are rebased, never single phyxels: a phyxel whose rest state moved while its
// neighbours' did not sees u_j - u_i jump by the old displacement, a spurious strain as large as
// the flow itself (docs/physics.md "Reference update"). A request for some phyxels (melting)
// rebases the bodies that hold them. What a rebase searches anew is only the rows of the
// neighbourhoods that moved: a row whose neighbours stayed, relative to it, within
// RestStateSettings::rebase_keep of its support since it was built keeps its neighbours, h and
// A^-1, so the cost of a rebase follows the part of the body that flowed (or turned).
//
// The elastic state survives the rebase: the material's stress-free shape, C_free = I + 2 eps_p
// in the old frame, is pulled into the new one as eps_p' = 1/2 (F^-T C_free F^-1 - I) (for
// eps_p = 0 minus the Euler-Almansi strain of F, rotation included). The body relaxes to
// exactly the shape it would have relaxed to before the rebase: the elastic stress is neither
// lost (eps_p' = 0) nor doubled, and not turned with the wrong rotation. That carried strain is not
// new flow: the trigger measures the growth of eps_p since the last rebase, or a body would be
// rebased every step.
//
// Surfels stay bound to the original rest positions: origin() and the accumulated gradient
// G_i = d(rest)/d(origin) give F relative to the origin as F_i G_i (origin_gradients()).
#pragma once

#include <cstdint>
#include <vector>

#include "sim/rest_state.h"

namespace pba {

// What one rebase of one body did (diagnostics: --stats, benchmarks, tests).
struct RebaseRecord {
  double time = 0;  // simulated time of the rebase
  std::size_t body = 0;
  double elastic_before = 0;  // max_i |eps_i - eps_p,i|_F before the rebase
  double carried = 0;         // max_i |eps_p,i|_F after (the carried elastic strain)
  std::size_t bounded = 0;    // phyxels whose carried strain the energy bound scaled down
  double energy_before = 0, energy_after = 0;  // StVK elastic energy of the body (J)
  double det_min = 0, det_max = 0;             // of F_i at the rebase
  double support_min = 0, support_max = 0;     // h_i after
  std::size_t neighbors_min = 0, neighbors_max = 0;
  std::size_t rows_rebuilt = 0;           // rows searched anew (the others kept, rest_state.h)
  double nearest_min = 0;                 // shortest rest-state edge |x_j - x_i| after
  double volume_min = 0, volume_max = 0;  // v_i after, relative to v_i at the start
  double omega_max = 0;                   // measured after the rebase (set by the simulator), rad/s
};

class ReferenceUpdate {
 public:
  // `melts` has one flag per body (empty = none): such a body is also rebased while its melted
  // phyxels flow, so that a liquid that cools solidifies in the shape it flowed into.
  // `materials` is viewed, not copied (sim/material.h): it must outlive this stage.
  ReferenceUpdate(const Phyxels& p, const MaterialTable& materials,
                  const std::vector<std::size_t>& body_begin, std::vector<std::uint8_t> melts = {});
  ReferenceUpdate(const Phyxels&, MaterialTable&&, const std::vector<std::size_t>&,
                  std::vector<std::uint8_t> = {}) = delete;

  // Melting trigger: a phyxel's elastic strain times its liquid fraction beyond kMeltFlow;
  // bodies without creep are rebased at most every kMeltInterval.
  static constexpr double kMeltFlow = 0.1;
  static constexpr double kMeltInterval = 0.025;  // s

  // One flag per body: the plastic strain of one of its phyxels has grown by more than the
  // body's flow threshold since the last rebase (|eps_p - eps_p,rebase|_F), or (melting bodies)
  // a melted phyxel has flowed: phi |eps - eps_p|_F > kMeltFlow, with `f` the current F_i.
  // Empty when none is due. A body is not rebased again within min_interval() of its last rebase.
  std::vector<std::uint8_t> due(const Phyxels& p, const std::vector<Mat3>& f, double time) const;
  // 1 / creep: the time in which the excess over yield relaxes by 1/e. Rebasing more often
  // gains no shape (the flow since the last rebase stays bounded by max meanwhile) and bakes
  // the particle-level noise of each F into the rest state again.
  double min_interval(std::size_t body) const;
  bool melts(std::size_t body) const { return body < melts_.size() && melts_[body]; }
  // Makes the current configuration of the flagged bodies their rest state. `f` are the
  // deformation gradients at the current positions (all phyxels).
  void rebase(Phyxels& p, Neighborhoods& nb, const std::vector<std::uint8_t>& bodies,
              const std::vector<Mat3>& f, const std::vector<int>& body_k,
              const RestStateSettings& s, double time);

  const std::vector<Vec3>& origin() const { return origin_; }
  // eps_p right after the last rebase of each phyxel (empty until the first): the plasticity
  // stage bounds the flow since then.
  const std::vector<Mat3>& baseline() const { return baseline_; }
  // F relative to the original rest state, F_i G_i, for each phyxel.
  std::vector<Mat3> origin_gradients(const std::vector<Mat3>& f) const;
  // Rebases so far, summed over bodies, and rest-state rows rebuilt (searched anew).
  std::size_t rebases() const { return rebases_; }
  std::size_t phyxels_rebuilt() const { return rebuilt_; }
  // One record per rebased body, in order.
  const std::vector<RebaseRecord>& records() const { return records_; }
  std::vector<RebaseRecord>& mutable_records() { return records_; }

  // Its evolving state (sim/state_archive.h).
  template <class A>
  void state(A& a) {
    a(origin_, origin_gradient_, baseline_, volume0_, last_rebase_, rebases_, rebuilt_, records_,
      drift_);
  }

 private:
  void rebase_body(Phyxels& p, std::size_t b, const std::vector<Mat3>& f, double time);
  std::vector<std::uint8_t> rows_to_rebuild(const Phyxels& p, const Neighborhoods& nb,
                                            const std::vector<std::uint8_t>& bodies, double keep);
  void measure_rebuilt(const Phyxels& p, const Neighborhoods& nb, std::size_t first_record,
                       const std::vector<std::uint8_t>& rows);

  const MaterialTable& materials_;
  std::vector<std::size_t> body_begin_;
  std::vector<std::uint8_t> melts_;
  std::vector<Vec3> origin_;
  std::vector<Mat3> origin_gradient_;  // G_i
  std::vector<Mat3> baseline_;         // eps_p right after the last rebase (empty = zero)
  std::vector<double> volume0_;        // v_i at the start (diagnostics)
  std::vector<double> last_rebase_;    // time of each body's last rebase
  // Per row, a bound on how far its neighbours moved relative to it since it was built
  // (rows_to_rebuild; empty until the first rebase).
  std::vector<double> drift_;
  std::size_t rebases_ = 0, rebuilt_ = 0;
  std::vector<RebaseRecord> records_;
};

}  // namespace pba
