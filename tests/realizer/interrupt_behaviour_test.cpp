// bmla:interrupt with include / exclude, on the public test scripts: parts of a block are stopped while
// the rest goes on; a cross-block start ties the second interrupt to a word of the running speech.
#include "realizer_test_support.hpp"

namespace dubravka::realizer::test {
namespace {

constexpr double kMs = 0.001;

TEST(InterruptBehaviour, ExcludeKeepsTheSpeechAndIncludeStopsItAtItsMark) {
  Harness h;
  const auto dir = shared_bml() / "bmlrealizertester/bml-1/asap/interruptbehavior";
  h.realizer().submit(read_text(dir / "testlongspeechandnod.xml"), BmlPriority::Normal, "testlongspeechandnod.xml");
  h.realizer().submit(read_text(dir / "testinterruptionspeech.xml"), BmlPriority::Normal, "testinterruptionspeech.xml");
  h.realizer().submit(read_text(dir / "testspeechinterrupt.xml"), BmlPriority::Normal, "testspeechinterrupt.xml");
  h.run_to_end();
  EXPECT_FALSE(h.has_warning("NO_SUCH_TARGET")) << "bml1:speech1:s1 must resolve across blocks";
  const double s1 = h.time_of("syncPointProgress", "bml1:speech1:s1");
  ASSERT_GT(s1, 0);
  // i1 (exclude speech1) stopped the nod before it began; the speech went on to s1.
  EXPECT_EQ(h.count("syncPointProgress", "bml1:nod1:start"), 0);
  // i2 (include speech1, at s1) stopped the speech there: bml1 ends at s1, its speech never ends.
  EXPECT_EQ(h.count("syncPointProgress", "bml1:speech1:end"), 0);
  EXPECT_NEAR(h.time_of("blockProgress", "bml1:end"), s1, kMs);
  // a1 started the preplanned "Oh no! I was interrupted." at the same moment.
  EXPECT_NEAR(h.time_of("blockProgress", "bml3:start"), s1, kMs);
  EXPECT_EQ(h.count("syncPointProgress", "bml3:speech1:end"), 1);
}

}  // namespace
}  // namespace dubravka::realizer::test
