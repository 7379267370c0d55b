// The one list of message types (idl/message_types.h) and what is derived from it: every topic
// has one message type, in the list's order, and a distinct DDS name under otaform/.
#include <gtest/gtest.h>

#include <set>
#include <string>
#include <string_view>
#include <tuple>
#include <vector>

#include "idl/messages.h"
#include "idl/topics.h"

namespace otaform::idl {
namespace {

TEST(MessageTypes, EveryTopicHasOneMessageTypeInTheListsOrder) {
  static_assert(std::tuple_size_v<AllMessages> == kTopicCount);
  std::vector<Topic> seen;
  for_each_message_type([&](auto msg) { seen.push_back(decltype(msg)::kTopic); });
  ASSERT_EQ(seen.size(), kTopicCount);
  for (std::size_t i = 0; i < kTopicCount; ++i) {
    EXPECT_EQ(seen[i], kAllTopics[i]) << "message type " << i;
    EXPECT_EQ(topic_index(kAllTopics[i]), i) << "topic " << topic_name(kAllTopics[i]);
  }
}

TEST(MessageTypes, TopicNamesAreDistinctAndUnderOtaform) {
  std::set<std::string_view> names;
  for (const Topic topic : kAllTopics) {
    const std::string_view name = topic_name(topic);
    EXPECT_EQ(name.substr(0, 8), "otaform/") << name;
    EXPECT_TRUE(names.insert(name).second) << "two topics named " << name;
  }
  EXPECT_EQ(topic_name(Topic::kTick), "otaform/tick");
  EXPECT_EQ(topic_name(Topic::kLink), "otaform/link");
  EXPECT_EQ(topic_name(Topic::kChannelRestore), "otaform/channel_restore");
}

}  // namespace
}  // namespace otaform::idl
