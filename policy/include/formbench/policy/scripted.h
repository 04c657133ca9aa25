// formbench's non-learned reference policy (SPEC §5 "Scripted controllers"): a load-feedback
// controller that reads exactly the paper's observation and nothing else. It infers the CoM in
// its own frame from the observed relative positions and loads (with all loads l_j of robots
// inside, sum_j l_j (p_j - CoM) = 0, so CoM - p_i = sum_j l_j dp_ij / sum_j l_j, paper Eq. 13-15),
// enters the footprint along its footprint rays, keeps clear of obstacles and teammates with its
// lidar and the relative positions, and, once the whole team is inside, drives the team centroid
// onto the CoM, which makes the loads uniform (SPEC §2's equal-load fact).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "formbench/policy/episode.h"

namespace formbench::policy {

// Gains of the load-feedback controller. The defaults are the values `formbench tune` found
// (NLOPT_LN_BOBYQA; the last two rounds of 30 evaluations each, the second starting from the
// first's best, on E1/E3/E5 x N = 3/10/20 x 12 training scenes from seed 1000000, disjoint from
// the evaluation seeds 0..149); the record is policy/results/tune_load_feedback.json.
struct LoadFeedbackGains {
  // 1/s: velocity per metre of (CoM - team centroid), all inside
  double k_com = 3.1707752426470055;
  // m/s: speed toward the footprint while outside
  double k_enter = 0.9880345165499038;
  // 1/s: pull toward the inferred CoM while teammates are outside
  double k_gather = 1.602271829596361;
  // m: clearance (beyond r_a) kept from the footprint edge
  double boundary_margin = 0.022500314876681287;
  // 1/s: push per metre of margin violated
  double k_boundary = 19.557193827115672;
  // teammates are kept sep_factor * r_a apart
  double sep_factor = 2.90108646332833;
  // 1/s: push per metre of spacing violated
  double k_sep = 16.0053693914648;
  // m/s: lidar repulsion at zero distance (linear to 0 at range)
  double k_obstacle = 0.300401069343085;
  // m/s: sideways deflection along an obstacle at zero distance
  double k_slide = 1.7772077369056827;
  // 1/s: angular velocity per radian of heading error
  double k_turn = 3.410684513776825;

  static constexpr int kCount = 10;
  std::array<double, kCount> to_array() const;
  static LoadFeedbackGains from_array(const std::array<double, kCount>& a);
  static const std::array<const char*, kCount>& names();
  // Search box used by `formbench tune`.
  static const std::array<double, kCount>& lower_bounds();
  static const std::array<double, kCount>& upper_bounds();
};

class LoadFeedbackController : public Controller {
 public:
  explicit LoadFeedbackController(LoadFeedbackGains gains = {});
  std::string name() const override { return "scripted:load-feedback"; }
  const ObservationLayout& layout() const override { return layout_; }
  std::unique_ptr<Controller> clone() const override;
  void reset(const std::vector<std::uint64_t>& episode_seeds, int n) override;
  void act(const float* obs, const std::vector<int>& slots, int n, int step,
           float* actions) override;
  const LoadFeedbackGains& gains() const { return gains_; }

  // The action of one agent from its observation row (the paper layout for n agents). heading,
  // when given, is the agent's heading as estimated from its previous observations (used only
  // to head for the arena's centre when nothing is in sight).
  // last_seen, when given, is the world point where the footprint was last seen; the robot
  // heads for it when no footprint ray hits.
  // held_push, when given, points to the agent's held obstacle push and smoothed goal direction
  // (world frame, two values), read and updated.
  Vec2 act_one(const float* obs, int n, const double* heading = nullptr,
               const Vec2* last_seen = nullptr, Vec2* held_push = nullptr) const;

 private:
  // Per-agent memory of the previous observation, enough to recover the heading.
  struct Memory {
    Vec2 prev_pos;
    bool has_prev = false;
    double heading = 0;
    bool has_heading = false;
    double ang_vel = 0;  // predicted angular velocity (odometry)
    Vec2 target;
    bool has_target = false;
    Vec2 held[2];  // held obstacle push and smoothed goal direction (world frame)
  };
  LoadFeedbackGains gains_;
  std::vector<Memory> memory_;
  ObservationLayout layout_ = ObservationLayout::paper();
};

// Gains as {"k_com": .., ...} and back (missing keys keep their defaults; unknown keys or
// non-finite values throw InputError naming source).
nlohmann::json gains_to_json(const LoadFeedbackGains& g);
LoadFeedbackGains gains_from_json(const nlohmann::json& j, const std::string& source);

// Names accepted after "scripted:".
std::vector<std::string> scripted_controller_names();

}  // namespace formbench::policy
