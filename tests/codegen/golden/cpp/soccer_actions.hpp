// generated from striker.fsc by fsc — do not edit
// The actions of platform soccer; implementations live in actions.cpp (yours).
#pragma once

#include "robot.hpp"

namespace striker_fsc {
namespace actions {

// Turn the head and body until the ball is seen
void SearchObject(Robot& robot);

// Walk towards the ball, ready to kick
void GoToPose(Robot& robot);

// Kick the ball straight ahead
void Kick(Robot& robot);

// Stand still in a stable posture
void Stand(Robot& robot);

// Turn on the spot to face the ball
void TurnToBall(Robot& robot);

// Walk around the ball until the opponent goal is straight ahead
void AlignToGoal(Robot& robot);

// Track the ball with the head
void LookAtBall(Robot& robot);

// Sweep the head from side to side to scan the field
void TurnHead(Robot& robot);

// Dive sideways to block the ball (goalkeeper)
void Dive(Robot& robot);

// Get up after a fall
void StandUp(Robot& robot);

}  // namespace actions
}  // namespace striker_fsc
