// bmla:chunkAfter with the public test scripts: the second chunk of an utterance starts when the
// first begins to retract, and takes over the body parts the first is still retracting.
#include "realizer_test_support.hpp"

namespace dubravka::realizer::test {
namespace {

constexpr double kMs = 0.001;

void run_pair(Harness& h, const std::string& folder) {
  const auto dir = shared_bml() / "bmlrealizertester/bml-1/asap" / folder;
  h.realizer().submit(read_text(dir / "firstchunk.xml"), BmlPriority::Normal, "firstchunk.xml");
  h.realizer().submit(read_text(dir / "secondchunk.xml"), BmlPriority::Normal, "secondchunk.xml");
  h.run_to_end();
}

TEST(Chunking, TheSecondChunkFollowsOnAsTheFirstRetracts) {
  Harness h;
  run_pair(h, "chunking");
  const double speech_end = h.time_of("syncPointProgress", "bml1:speech1:end");
  const double relax = h.time_of("syncPointProgress", "bml1:g1:relax");
  ASSERT_GT(speech_end, 5);
  ASSERT_GT(relax, 0);
  // It does not wait for the left hand's retraction: it starts at the later of speech end and relax.
  EXPECT_NEAR(h.time_of("blockProgress", "bml2:start"), std::max(speech_end, relax), kMs);
  EXPECT_LT(h.time_of("blockProgress", "bml2:start"), h.time_of("syncPointProgress", "bml1:g1:end"));
  // Different hands: the first chunk's beat retracts in full alongside the second chunk.
  EXPECT_EQ(h.count("syncPointProgress", "bml1:g1:end"), 1);
  EXPECT_FALSE(h.has_warning("IMPOSSIBLE_TO_SCHEDULE"));
  EXPECT_NEAR(h.time_of("syncPointProgress", "bml2:g1:stroke"), h.time_of("syncPointProgress", "bml2:speech1:this"), kMs);
}

TEST(Chunking, TheSecondChunkTakesOverAHandTheFirstIsStillRetracting) {
  Harness h;
  run_pair(h, "chunkingconflictres");
  const double handover = h.time_of("blockProgress", "bml2:start");
  ASSERT_GT(handover, 5);
  EXPECT_TRUE(h.has_warning("IMPOSSIBLE_TO_SCHEDULE", "bml1:g1 retraction cut: chunk bml2:g1 takes the"));
  EXPECT_EQ(h.count("syncPointProgress", "bml1:g1:end"), 0);  // cut off, never reported
  EXPECT_NEAR(h.time_of("blockProgress", "bml1:end"), handover, kMs);
  EXPECT_EQ(h.count("syncPointProgress", "bml2:g1:end"), 1);  // and the second chunk's gesture is not dropped
}

TEST(Chunking, AChunkAfterABlockThatIsNotThereStartsNow) {
  Harness h;
  h.realizer().submit(R"(<bml xmlns="http://www.bml-initiative.org/bml/bml-1.0" xmlns:bmla="http://www.asap-project.org/bmla" id="b2" bmla:chunkAfter="gone"><head id="n" lexeme="NOD"/></bml>)");
  h.run_to_end();
  EXPECT_NEAR(h.time_of("blockProgress", "b2:start"), 0, kMs);
}

}  // namespace
}  // namespace dubravka::realizer::test
