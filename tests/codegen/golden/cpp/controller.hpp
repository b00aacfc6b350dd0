// generated from striker.fsc by fsc — do not edit
// Controller Striker: 3 states, 3 transitions.
#pragma once

#include "fsc/runtime.hpp"
#include "robot.hpp"
#include "soccer_actions.hpp"

namespace striker_fsc {

// A condition such as `robot.x == robot.x` is the design's business (fsc check looks at the
// design); it must not stop a -Wall -Wextra -Werror build of correct generated code.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wtautological-compare"
#pragma GCC diagnostic ignored "-Wparentheses"
#pragma GCC diagnostic ignored "-Wlogical-not-parentheses"
#pragma GCC diagnostic ignored "-Wint-in-bool-context"

namespace transitions {
// transition BallKnownT: SearchBallState -> GoToBallState
struct BallKnownT final : ::fsc::Transition<::striker_fsc::Robot, BallKnownT> {
  static constexpr const char* id = "BallKnownT";
  static constexpr int index = 0;
  static constexpr int target_leaf = 2;

  FSC_INLINE static bool condition([[maybe_unused]] const ::striker_fsc::Robot& robot) {
    return FSC_RARELY_BEGIN(
#line 4 "../striker.fsc"
                                               robot.ballknown
#line 31 "controller.hpp"
    ) FSC_RARELY_END;
  }
};
// transition BallUnknownT: KickState -> SearchBallState
struct BallUnknownT final : ::fsc::Transition<::striker_fsc::Robot, BallUnknownT> {
  static constexpr const char* id = "BallUnknownT";
  static constexpr int index = 1;
  static constexpr int target_leaf = 0;

  FSC_INLINE static bool condition([[maybe_unused]] const ::striker_fsc::Robot& robot) {
    return FSC_RARELY_BEGIN(
#line 8 "../striker.fsc"
                                                 !robot.ballknown
#line 45 "controller.hpp"
    ) FSC_RARELY_END;
  }
};
// transition CloseEnoughT: GoToBallState -> KickState
struct CloseEnoughT final : ::fsc::Transition<::striker_fsc::Robot, CloseEnoughT> {
  static constexpr const char* id = "CloseEnoughT";
  static constexpr int index = 2;
  static constexpr int target_leaf = 1;

  FSC_INLINE static bool condition([[maybe_unused]] const ::striker_fsc::Robot& robot) {
    return FSC_RARELY_BEGIN(
#line 12 "../striker.fsc"
                                                 robot.ball.distance < 0.3
#line 59 "controller.hpp"
    ) FSC_RARELY_END;
  }
};
}  // namespace transitions

#pragma GCC diagnostic pop

namespace states {
// state SearchBallState
struct SearchBallState final : ::fsc::State<::striker_fsc::Robot, SearchBallState> {
  static constexpr const char* id = "SearchBallState";

  // its actions in order; `first`: the place of the first in the step's list of actions
  template <class Trace>
  FSC_INLINE static void actions(::striker_fsc::Robot& robot, [[maybe_unused]] Trace& trace,
                      [[maybe_unused]] int first) {
#line 5 "../striker.fsc"
    ::striker_fsc::actions::SearchObject(robot);
#line 78 "controller.hpp"
  }
};
// state KickState
struct KickState final : ::fsc::State<::striker_fsc::Robot, KickState> {
  static constexpr const char* id = "KickState";

  // its actions in order; `first`: the place of the first in the step's list of actions
  template <class Trace>
  FSC_INLINE static void actions(::striker_fsc::Robot& robot, [[maybe_unused]] Trace& trace,
                      [[maybe_unused]] int first) {
#line 9 "../striker.fsc"
    ::striker_fsc::actions::Kick(robot);
#line 91 "controller.hpp"
  }
};
// state GoToBallState
struct GoToBallState final : ::fsc::State<::striker_fsc::Robot, GoToBallState> {
  static constexpr const char* id = "GoToBallState";

  // its actions in order; `first`: the place of the first in the step's list of actions
  template <class Trace>
  FSC_INLINE static void actions(::striker_fsc::Robot& robot, [[maybe_unused]] Trace& trace,
                      [[maybe_unused]] int first) {
#line 13 "../striker.fsc"
    ::striker_fsc::actions::GoToPose(robot);
#line 104 "controller.hpp"
  }
};
}  // namespace states

class Striker final : public ::fsc::Controller<::striker_fsc::Robot, Striker> {
 public:
  using Robot = ::striker_fsc::Robot;
  static constexpr const char* name = "Striker";
  static constexpr int initial_leaf = 0;
  static constexpr int leaf_count = 3;
  static constexpr int transition_count = 3;
  static constexpr bool decide_act = false;  // step order
  // the live link's hello line (SPEC section 9), with the design file's SHA-256
  static constexpr const char* link_hello = "{\"protocol\":1,\"machine\":\"Striker\",\"sha256\":\"12d8645c192608b115b98bda732bc60434054e5d0f0f4034c96e9557f05caf33\",\"states\":[\"SearchBallState\",\"KickState\",\"GoToBallState\"],\"transitions\":[\"BallKnownT\",\"BallUnknownT\",\"CloseEnoughT\"],\"period\":0.01}";
  static constexpr double link_period = 0.01;  // "@time" = step * period by default

  using ::fsc::Controller<Robot, Striker>::Controller;

  // One step for the active leaf: actions of
  // the chain outermost first, transitions from the leaf outward (SPEC section 2); a transition
  // taken stores the next leaf. Returns the index of the transition taken or -1.
  template <class Trace>
  int dispatch([[maybe_unused]] Trace& trace, [[maybe_unused]] double now,
               [[maybe_unused]] bool given) {
    [[maybe_unused]] Robot& robot = robot_;
    int& leaf = leaf_;
    switch (leaf) {
      case 0: {  // SearchBallState
        ::striker_fsc::states::SearchBallState::actions(robot, trace, 0);
        if (::striker_fsc::transitions::BallKnownT::check(robot, trace)) {
          leaf = 2;
          return 0;
        }
        return -1;
      }
      case 1: {  // KickState
        ::striker_fsc::states::KickState::actions(robot, trace, 0);
        if (::striker_fsc::transitions::BallUnknownT::check(robot, trace)) {
          leaf = 0;
          return 1;
        }
        return -1;
      }
      case 2: {  // GoToBallState
        ::striker_fsc::states::GoToBallState::actions(robot, trace, 0);
        if (::striker_fsc::transitions::CloseEnoughT::check(robot, trace)) {
          leaf = 1;
          return 2;
        }
        return -1;
      }
      default:
        return -1;
    }
  }

  static const ::fsc::LeafInfo& leaf_info(int leaf) {
    static constexpr const char* active0[] = {"SearchBallState", nullptr};
    static constexpr const char* actions0[] = {"SearchObject", nullptr};
    static constexpr const char* active1[] = {"KickState", nullptr};
    static constexpr const char* actions1[] = {"Kick", nullptr};
    static constexpr const char* active2[] = {"GoToBallState", nullptr};
    static constexpr const char* actions2[] = {"GoToPose", nullptr};
    static constexpr ::fsc::LeafInfo table[] = {
        {"SearchBallState", active0, actions0, false},
        {"KickState", active1, actions1, false},
        {"GoToBallState", active2, actions2, false},
    };
    return table[leaf];
  }

  static const char* transition_id(int transition) {
    static const char* const ids[] = {
        "BallKnownT",
        "BallUnknownT",
        "CloseEnoughT",
        nullptr};
    return ids[transition];
  }
};

}  // namespace striker_fsc
