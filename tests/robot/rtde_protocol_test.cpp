// RTDE packages byte by byte against ../shared/reference/ur-interfaces.md §1.
#include <gtest/gtest.h>

#include "lightpaint/core/error.hpp"
#include "lightpaint/robot/rtde_protocol.hpp"

namespace lightpaint::rtde {
namespace {

using Bytes = std::vector<std::uint8_t>;

TEST(RtdeProtocol, handshake_requests_have_the_reference_bytes) {
  EXPECT_EQ(request_protocol_version(2), (Bytes{0x00, 0x05, 0x56, 0x00, 0x02}));
  EXPECT_EQ(package(kGetUrcontrolVersion), (Bytes{0x00, 0x03, 0x76}));
  EXPECT_EQ(package(kStart), (Bytes{0x00, 0x03, 0x53}));
  EXPECT_EQ(package(kPause), (Bytes{0x00, 0x03, 0x50}));
  // Frequencies as big-endian doubles.
  const Bytes f125 = setup_outputs(125.0, {"timestamp"});
  EXPECT_EQ(Bytes(f125.begin() + 3, f125.begin() + 11),
            (Bytes{0x40, 0x5F, 0x40, 0x00, 0x00, 0x00, 0x00, 0x00}));
  const Bytes f500 = setup_outputs(500.0, {"timestamp"});
  EXPECT_EQ(Bytes(f500.begin() + 3, f500.begin() + 5), (Bytes{0x40, 0x7F}));
  const Bytes f62 = setup_outputs(62.5, {"timestamp"});
  EXPECT_EQ(Bytes(f62.begin() + 3, f62.begin() + 5), (Bytes{0x40, 0x4F}));
}

const std::vector<std::string> kRecipe{"timestamp", "actual_TCP_pose", "target_TCP_pose",
                                       "actual_q",  "robot_mode",      "runtime_state"};

TEST(RtdeProtocol, the_reference_recipe_is_an_86_byte_request_and_164_byte_packages) {
  const Bytes req = setup_outputs(125, kRecipe);
  ASSERT_EQ(req.size(), 86u);
  EXPECT_EQ(req[0], 0x00);
  EXPECT_EQ(req[1], 86);
  EXPECT_EQ(req[2], 'O');
  EXPECT_EQ(std::string(req.begin() + 11, req.end()),
            "timestamp,actual_TCP_pose,target_TCP_pose,actual_q,robot_mode,runtime_state");

  const Recipe r(7, kRecipe);
  EXPECT_EQ(r.types(), (std::vector<std::string>{"DOUBLE", "VECTOR6D", "VECTOR6D", "VECTOR6D",
                                                 "INT32", "UINT32"}));
  RobotState s;
  s.timestamp = 1.5;
  s.actual_TCP_pose = {0.1, 0.2, 0.3, 0.4, 0.5, 0.6};
  s.target_TCP_pose = {1, 2, 3, 4, 5, 6};
  s.actual_q = {-1, -2, -3, -4, -5, -6};
  s.robot_mode = -1;
  s.runtime_state = 0xA1B2C3D4;
  Bytes pkg;
  r.encode(s, pkg);
  ASSERT_EQ(pkg.size(), 164u);
  EXPECT_EQ(pkg[0], 0x00);
  EXPECT_EQ(pkg[1], 0xA4);
  EXPECT_EQ(pkg[2], 0x55);
  EXPECT_EQ(pkg[3], 7);  // the recipe id
  // timestamp 1.5 = 3F F8 00 ..., at offset 4
  EXPECT_EQ(pkg[4], 0x3F);
  EXPECT_EQ(pkg[5], 0xF8);
  // robot_mode -1 at 156 (two's complement), runtime_state at 160, big endian
  EXPECT_EQ(Bytes(pkg.begin() + 156, pkg.begin() + 160), (Bytes{0xFF, 0xFF, 0xFF, 0xFF}));
  EXPECT_EQ(Bytes(pkg.begin() + 160, pkg.end()), (Bytes{0xA1, 0xB2, 0xC3, 0xD4}));
  // actual_q[0] = -1.0 = BF F0 00 ... at 108
  EXPECT_EQ(pkg[108], 0xBF);
  EXPECT_EQ(pkg[109], 0xF0);

  RobotState back;
  ASSERT_TRUE(r.decode(std::span(pkg).subspan(3), back));
  EXPECT_EQ(back.timestamp, 1.5);
  EXPECT_EQ(back.actual_TCP_pose, s.actual_TCP_pose);
  EXPECT_EQ(back.target_TCP_pose, s.target_TCP_pose);
  EXPECT_EQ(back.actual_q, s.actual_q);
  EXPECT_EQ(back.robot_mode, -1);
  EXPECT_EQ(back.runtime_state, 0xA1B2C3D4u);
  // Another recipe's id or a short package is not decoded.
  Bytes wrong = pkg;
  wrong[3] = 8;
  EXPECT_FALSE(r.decode(std::span(wrong).subspan(3), back));
  EXPECT_FALSE(r.decode(std::span(pkg).subspan(3, 100), back));
}

TEST(RtdeProtocol, replies_and_text_messages) {
  EXPECT_EQ(accepted_reply(kRequestProtocolVersion, true), (Bytes{0x00, 0x04, 0x56, 0x01}));
  EXPECT_EQ(accepted_reply(kStart, false), (Bytes{0x00, 0x04, 0x53, 0x00}));
  const Bytes v = version_reply(5, 11, 1, 108318);
  ASSERT_EQ(v.size(), 19u);
  EXPECT_EQ(Bytes(v.begin(), v.begin() + 7), (Bytes{0x00, 0x13, 0x76, 0, 0, 0, 5}));
  const Bytes o = setup_outputs_reply(3, {"DOUBLE", "NOT_FOUND"});
  EXPECT_EQ(o[2], 'O');
  EXPECT_EQ(o[3], 3);
  EXPECT_EQ(std::string(o.begin() + 4, o.end()), "DOUBLE,NOT_FOUND");
  const Bytes m = text_message("hi", "src", 2);
  EXPECT_EQ(m, (Bytes{0x00, 0x0B, 0x4D, 2, 'h', 'i', 3, 's', 'r', 'c', 2}));
  const TextMessage t = parse_text_message(std::span(m).subspan(3));
  EXPECT_EQ(t.message, "hi");
  EXPECT_EQ(t.source, "src");
  EXPECT_EQ(t.level, 2);
  EXPECT_THROW(parse_text_message(std::span(m).subspan(3, 4)), Error);
}

TEST(RtdeProtocol, output_names_types_and_registers) {
  EXPECT_EQ(output_field("actual_TCP_pose")->type, Type::VECTOR6D);
  EXPECT_EQ(output_field("speed_scaling")->type, Type::DOUBLE);
  EXPECT_EQ(output_field("output_int_register_24")->type, Type::INT32);
  EXPECT_EQ(output_field("output_double_register_47")->type, Type::DOUBLE);
  EXPECT_FALSE(output_field("output_int_register_48"));
  EXPECT_FALSE(output_field("output_int_register_024"));
  EXPECT_FALSE(output_field("actual_TCP_pos"));  // misspelt
  EXPECT_THROW(Recipe(1, {"timestamp", "actual_TCP_pos"}), InputError);
  EXPECT_EQ(type_size(Type::VECTOR6INT32), 24u);
  EXPECT_EQ(*parse_type("UINT64"), Type::UINT64);
  EXPECT_FALSE(parse_type("NOT_FOUND"));
  // More than 2048 bytes of names is refused before sending.
  std::vector<std::string> many(200, "output_double_register_10");
  EXPECT_THROW(setup_outputs(125, many), InputError);
}

TEST(RtdeProtocol, the_splitter_reassembles_packages_across_reads) {
  const Bytes a = text_message("abc", "x", 3), b = package(kStart);
  Bytes stream = a;
  stream.insert(stream.end(), b.begin(), b.end());
  PackageSplitter sp;
  std::uint8_t type = 0;
  std::span<const std::uint8_t> payload;
  sp.feed(stream.data(), 5);
  EXPECT_FALSE(sp.next(type, payload));
  sp.feed(stream.data() + 5, stream.size() - 5);
  ASSERT_TRUE(sp.next(type, payload));
  EXPECT_EQ(type, kTextMessage);
  EXPECT_EQ(parse_text_message(payload).message, "abc");
  ASSERT_TRUE(sp.next(type, payload));
  EXPECT_EQ(type, kStart);
  EXPECT_TRUE(payload.empty());
  EXPECT_FALSE(sp.next(type, payload));
  const Bytes corrupt{0x00, 0x02, 0x55};
  sp.feed(corrupt.data(), corrupt.size());
  EXPECT_THROW(sp.next(type, payload), Error);
}

}  // namespace
}  // namespace lightpaint::rtde
