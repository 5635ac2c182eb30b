#include "vantage/runtime/graph.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace vantage::runtime {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

struct Source final : Component {
  bool step(Context&) override { return false; }
  OutputPort<int>& out = add_output<int>("out");
  OutputPort<double>& real = add_output<double>("real");
};

struct Sink final : Component {
  bool step(Context&) override { return false; }
  InputPort<int>& in = add_input<int>("in", kRequired);
  InputPort<int>& optional_in = add_input<int>("optional_in", kOptional);
  InputPort<int>& latest = add_latest_input<int>("latest", kOptional);
};

// Expects `fn` to throw std::invalid_argument whose message contains every fragment.
template <class Fn>
std::string message_of(Fn&& fn) {
  try {
    fn();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "<no exception>";
}

TEST(GraphBuilder, TypeMismatchNamesBothPorts) {
  GraphBuilder b;
  b.add<Source>("camera", {});
  b.add<Sink>("mapping", {});
  EXPECT_THAT(message_of([&] { b.connect("camera.real", "mapping.in"); }),
              AllOf(HasSubstr("camera.real"), HasSubstr("mapping.in"), HasSubstr("type mismatch"),
                    HasSubstr("double"), HasSubstr("int")));
}

TEST(GraphBuilder, SecondProducerOnOneInputNamesBothPorts) {
  GraphBuilder b;
  b.add<Source>("a", {});
  b.add<Source>("b", {});
  b.add<Sink>("sink", {});
  b.connect("a.out", "sink.in");
  EXPECT_THAT(message_of([&] { b.connect("b.out", "sink.in"); }),
              AllOf(HasSubstr("b.out"), HasSubstr("sink.in"), HasSubstr("a.out")));
  // Latest inputs take one writer too.
  b.connect("a.out", "sink.latest");
  EXPECT_THAT(message_of([&] { b.connect("b.out", "sink.latest"); }),
              AllOf(HasSubstr("b.out"), HasSubstr("sink.latest")));
}

TEST(GraphBuilder, RequiredInputMustBeConnected) {
  GraphBuilder b;
  b.add<Sink>("sink", {});
  EXPECT_THAT(message_of([&] { (void)b.build(); }),
              AllOf(HasSubstr("sink.in"), HasSubstr("not connected")));
}

TEST(GraphBuilder, OptionalInputsMayStayUnconnected) {
  GraphBuilder b;
  b.add<Source>("src", {});
  Sink& sink = b.add<Sink>("sink", {});
  b.connect("src.out", "sink.in");
  Graph g = b.build();
  EXPECT_EQ(g.size(), 2u);
  int v = 0;
  EXPECT_FALSE(sink.optional_in.try_pop(v));
  EXPECT_FALSE(sink.optional_in.has_data());
  EXPECT_FALSE(sink.latest.read());
  EXPECT_EQ(&g.get<Sink>("sink"), &sink);
  EXPECT_THROW(g.get<Source>("sink"), std::invalid_argument);
}

TEST(GraphBuilder, BadNamesAndDirections) {
  GraphBuilder b;
  b.add<Source>("src", {});
  b.add<Sink>("sink", {});
  EXPECT_THROW(b.add<Source>("src", {}), std::invalid_argument);
  EXPECT_THROW(b.add<Source>("a.b", {}), std::invalid_argument);
  EXPECT_THROW(b.add<Source>("", {}), std::invalid_argument);
  EXPECT_THAT(message_of([&] { b.connect("src.nope", "sink.in"); }), HasSubstr("src.nope"));
  EXPECT_THAT(message_of([&] { b.connect("ghost.out", "sink.in"); }), HasSubstr("ghost"));
  EXPECT_THAT(message_of([&] { b.connect("sink.in", "sink.in"); }),
              HasSubstr("is an input, not an output"));
  EXPECT_THAT(message_of([&] { b.connect("src.out", "src.out"); }),
              HasSubstr("is an output, not an input"));
  EXPECT_THAT(message_of([&] { b.connect("src.out", "sink.in", {.capacity = 0}); }),
              AllOf(HasSubstr("src.out"), HasSubstr("sink.in"), HasSubstr("capacity")));
  EXPECT_THAT(message_of([&] { b.connect("srcout", "sink.in"); }), HasSubstr("component.port"));
  EXPECT_THROW(b.add<Source>("p", ScheduleConfig{.period_s = -1.0}), std::invalid_argument);
  EXPECT_THROW(b.add<Source>("q", ScheduleConfig{.fifo_priority = 100}), std::invalid_argument);
}

TEST(GraphBuilder, DuplicatePortNameThrowsInConstructor) {
  struct Bad final : Component {
    bool step(Context&) override { return false; }
    InputPort<int>& a = add_input<int>("x");
    OutputPort<int>& b = add_output<int>("x");
  };
  EXPECT_THROW(Bad{}, std::invalid_argument);
}

TEST(GraphBuilder, QueueConnectionUsesCapacityAndPolicy) {
  GraphBuilder b;
  Source& src = b.add<Source>("src", {});
  Sink& sink = b.add<Sink>("sink", {});
  b.connect("src.out", "sink.in", {.capacity = 2, .policy = OverflowPolicy::kReject});
  b.connect("src.out", "sink.optional_in", {.capacity = 2, .policy = OverflowPolicy::kDropOldest});
  Graph g = b.build();
  EXPECT_EQ(sink.in.capacity(), 2u);
  EXPECT_TRUE(src.out.try_push(1));
  EXPECT_TRUE(src.out.try_push(2));
  EXPECT_FALSE(src.out.try_push(3));  // the reject queue is full; the drop_oldest one is not
  EXPECT_EQ(sink.in.dropped(), 1u);
  EXPECT_EQ(sink.optional_in.dropped(), 1u);
  EXPECT_EQ(sink.input_drops(), 2u);
  int v = 0;
  ASSERT_TRUE(sink.in.try_pop(v));
  EXPECT_EQ(v, 1);
  ASSERT_TRUE(sink.optional_in.try_pop(v));
  EXPECT_EQ(v, 2);
  ASSERT_TRUE(sink.optional_in.try_pop(v));
  EXPECT_EQ(v, 3);
  EXPECT_THROW((void)sink.in.read(), std::logic_error);
}

TEST(GraphBuilder, LatestOutputFansOutToManyReaders) {
  GraphBuilder b;
  Source& src = b.add<Source>("src", {});
  Sink& s1 = b.add<Sink>("s1", {});
  Sink& s2 = b.add<Sink>("s2", {});
  Sink& s3 = b.add<Sink>("s3", {});
  for (const char* s : {"s1", "s2", "s3"}) {
    b.connect("src.out", std::string(s) + ".latest");
  }
  b.connect("src.out", "s1.in");
  b.connect("src.out", "s2.in");
  b.connect("src.out", "s3.in");
  Graph g = b.build();
  EXPECT_EQ(src.out.sink_count(), 6u);
  const std::uint32_t wake_before = s2.wake_signal().value();
  EXPECT_TRUE(src.out.try_push(7));
  EXPECT_TRUE(src.out.try_push(8));
  EXPECT_NE(s2.wake_signal().value(), wake_before) << "delivery must wake the consumer";
  for (Sink* s : {&s1, &s2, &s3}) {
    EXPECT_TRUE(s->latest.has_data());
    const LatestView<int> view = s->latest.read();
    ASSERT_TRUE(view);
    EXPECT_TRUE(view.is_new);
    EXPECT_EQ(*view.value, 8);
    EXPECT_FALSE(s->latest.has_data());
    int v = 0;
    ASSERT_TRUE(s->in.try_pop(v));
    EXPECT_EQ(v, 7);
  }
}

}  // namespace
}  // namespace vantage::runtime
