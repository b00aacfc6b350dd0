/**
 * Declarations of the striker's skills with the defaults of their arguments.
 */

/** Walks to the ball and stops behind it. */
option(GoToBall, args((float)(1.f) speed,
                      (float)(200.f) stopDistance));

/** Kicks the ball once: target when the kick is over. */
option(Kick, args((KickInfo::KickType)(KickInfo::forward) kickType,
                  (bool)(false) mirrored));

/** Stands still. */
option(Stand, args((bool)(false) high));

/** Turns the head to find the ball. */
option(SearchBall);
