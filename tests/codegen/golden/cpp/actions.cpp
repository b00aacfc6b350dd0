// created by fsc from striker.fsc once; this file is yours: fsc never overwrites it
// Stub implementations of the actions of platform soccer: replace them with calls
// into your robot software.
#include "soccer_actions.hpp"

namespace striker_fsc {
namespace actions {

// Turn the head and body until the ball is seen
void SearchObject(::striker_fsc::Robot& robot) {
  (void)robot;
}

// Walk towards the ball, ready to kick
void GoToPose(::striker_fsc::Robot& robot) {
  (void)robot;
}

// Kick the ball straight ahead
void Kick(::striker_fsc::Robot& robot) {
  (void)robot;
}

// Stand still in a stable posture
void Stand(::striker_fsc::Robot& robot) {
  (void)robot;
}

// Turn on the spot to face the ball
void TurnToBall(::striker_fsc::Robot& robot) {
  (void)robot;
}

// Walk around the ball until the opponent goal is straight ahead
void AlignToGoal(::striker_fsc::Robot& robot) {
  (void)robot;
}

// Track the ball with the head
void LookAtBall(::striker_fsc::Robot& robot) {
  (void)robot;
}

// Sweep the head from side to side to scan the field
void TurnHead(::striker_fsc::Robot& robot) {
  (void)robot;
}

// Dive sideways to block the ball (goalkeeper)
void Dive(::striker_fsc::Robot& robot) {
  (void)robot;
}

// Get up after a fall
void StandUp(::striker_fsc::Robot& robot) {
  (void)robot;
}

}  // namespace actions
}  // namespace striker_fsc
