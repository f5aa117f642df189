// The slow set's share of issue 16's kill test: 20 random SIGKILLs per stage
// (simulate, surface, render), each followed by a rerun (the fast set runs 3).
#include "tests/integration/interruption_util.h"

namespace vslsph {
namespace {

TEST(InterruptionSlow, TwentyRandomKillsOfEveryStageLeaveTheUninterruptedFiles) { test::survive_random_kills(20, 7); }

}  // namespace
}  // namespace vslsph
