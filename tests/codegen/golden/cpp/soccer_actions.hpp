// generated from striker.fsc by fsc — do not edit
// The actions of platform soccer; implementations live in actions.cpp (yours).
#pragma once

#include "robot.hpp"

namespace striker_fsc {
namespace actions {

// Turn the head and body until the ball is seen
void SearchObject(::striker_fsc::Robot& robot);

// Walk towards the ball, ready to kick
void GoToPose(::striker_fsc::Robot& robot);

// Kick the ball straight ahead
void Kick(::striker_fsc::Robot& robot);

// Stand still in a stable posture
void Stand(::striker_fsc::Robot& robot);

// Turn on the spot to face the ball
void TurnToBall(::striker_fsc::Robot& robot);

// Walk around the ball until the opponent goal is straight ahead
void AlignToGoal(::striker_fsc::Robot& robot);

// Track the ball with the head
void LookAtBall(::striker_fsc::Robot& robot);

// Sweep the head from side to side to scan the field
void TurnHead(::striker_fsc::Robot& robot);

// Dive sideways to block the ball (goalkeeper)
void Dive(::striker_fsc::Robot& robot);

// Get up after a fall
void StandUp(::striker_fsc::Robot& robot);

}  // namespace actions
}  // namespace striker_fsc
