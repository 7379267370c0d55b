// The live view's server over loopback TCP, with websocketpp's own client (and, for a client that
// stops reading, a socket that spoke the handshake by hand): what a client gets, in which order,
// and that a slow one costs only itself.
#include "output/live_server.h"

#define ASIO_STANDALONE
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>
#include <websocketpp/client.hpp>
#include <websocketpp/config/asio_no_tls_client.hpp>

#include "output/foxglove_protocol.h"

namespace otaform::output {
namespace {

using nlohmann::json;
using std::chrono::milliseconds;
using WsClient = websocketpp::client<websocketpp::config::asio_client>;

/// A Message Data frame, read.
struct DataFrame {
  std::uint32_t subscription = 0;
  std::uint64_t log_time_ns = 0;
  json payload;
};

DataFrame read_data_frame(const std::string& bytes) {
  DataFrame f;
  EXPECT_EQ(static_cast<std::uint8_t>(bytes.at(0)), foxglove::kMessageDataOpcode);
  for (int b = 0; b < 4; ++b) {
    f.subscription |= static_cast<std::uint32_t>(static_cast<std::uint8_t>(bytes.at(1 + b)))
                      << (8 * b);
  }
  for (int b = 0; b < 8; ++b) {
    f.log_time_ns |= static_cast<std::uint64_t>(static_cast<std::uint8_t>(bytes.at(5 + b)))
                     << (8 * b);
  }
  f.payload = json::parse(bytes.substr(foxglove::kMessageDataHeaderBytes));
  return f;
}

/// A Foxglove WebSocket client on its own thread that keeps everything it receives.
class TestClient {
 public:
  explicit TestClient(std::uint16_t port, bool offer_subprotocol = true) {
    client_.clear_access_channels(websocketpp::log::alevel::all);
    client_.clear_error_channels(websocketpp::log::elevel::all);
    client_.init_asio();
    client_.set_message_handler([this](websocketpp::connection_hdl, WsClient::message_ptr m) {
      std::lock_guard<std::mutex> lock(mutex_);
      if (m->get_opcode() == websocketpp::frame::opcode::text) {
        texts_.push_back(json::parse(m->get_payload()));
      } else {
        frames_.push_back(read_data_frame(m->get_payload()));
      }
      changed_.notify_all();
    });
    client_.set_close_handler([this](websocketpp::connection_hdl h) {
      std::lock_guard<std::mutex> lock(mutex_);
      close_code_ = client_.get_con_from_hdl(h)->get_remote_close_code();
      changed_.notify_all();
    });
    client_.set_fail_handler([this](websocketpp::connection_hdl h) {
      std::lock_guard<std::mutex> lock(mutex_);
      refused_with_ = client_.get_con_from_hdl(h)->get_response_code();
      changed_.notify_all();
    });
    std::error_code ec;
    const auto con = client_.get_connection("ws://127.0.0.1:" + std::to_string(port), ec);
    EXPECT_FALSE(ec) << ec.message();
    if (offer_subprotocol) con->add_subprotocol(foxglove::kSubprotocol);
    hdl_ = con->get_handle();
    client_.connect(con);
    thread_ = std::thread([this] { client_.run(); });
  }
  ~TestClient() {
    std::error_code ec;
    client_.close(hdl_, websocketpp::close::status::normal, "", ec);
    client_.stop();
    thread_.join();
  }

  /// Waits up to 10 s for `done` (under the lock); whether it came true.
  bool wait(const std::function<bool()>& done) {
    std::unique_lock<std::mutex> lock(mutex_);
    return changed_.wait_for(lock, std::chrono::seconds(10), done);
  }
  bool wait_for_texts(std::size_t n) {
    return wait([&] { return texts_.size() >= n; });
  }
  bool wait_for_frames(std::size_t n) {
    return wait([&] { return frames_.size() >= n; });
  }

  void send(const json& message) {
    std::error_code ec;
    client_.send(hdl_, message.dump(), websocketpp::frame::opcode::text, ec);
    EXPECT_FALSE(ec) << ec.message();
  }
  void send_binary(const std::string& bytes) {
    std::error_code ec;
    client_.send(hdl_, bytes, websocketpp::frame::opcode::binary, ec);
    EXPECT_FALSE(ec) << ec.message();
  }
  void subscribe(std::uint32_t id, std::uint32_t channel) {
    send({{"op", "subscribe"}, {"subscriptions", {{{"id", id}, {"channelId", channel}}}}});
  }
  /// Returns once the server has handled what was sent before: it answers an unsubscribe of a
  /// subscription that does not exist (id 999999) with a Status, which this waits for.
  void sync() {
    const std::size_t before = texts().size();
    send({{"op", "unsubscribe"}, {"subscriptionIds", {999999}}});
    ASSERT_TRUE(wait_for_texts(before + 1));
  }

  std::vector<json> texts() {
    std::lock_guard<std::mutex> lock(mutex_);
    return texts_;
  }
  std::vector<DataFrame> frames() {
    std::lock_guard<std::mutex> lock(mutex_);
    return frames_;
  }
  /// The ids the Advertise messages so far gave `topic` (in order).
  std::vector<std::uint32_t> ids_of(const std::string& topic) {
    std::vector<std::uint32_t> ids;
    for (const json& t : texts()) {
      if (t["op"] != "advertise") continue;
      for (const json& c : t["channels"]) {
        if (c["topic"] == topic) ids.push_back(c["id"].get<std::uint32_t>());
      }
    }
    return ids;
  }
  std::uint32_t id_of(const std::string& topic) {
    const auto ids = ids_of(topic);
    EXPECT_FALSE(ids.empty()) << topic << " was not advertised";
    return ids.empty() ? 0 : ids.back();
  }
  int close_code() {
    std::lock_guard<std::mutex> lock(mutex_);
    return close_code_;
  }
  int refused_with() {
    std::lock_guard<std::mutex> lock(mutex_);
    return refused_with_;
  }

 private:
  WsClient client_;
  websocketpp::connection_hdl hdl_;
  std::thread thread_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::vector<json> texts_;
  std::vector<DataFrame> frames_;
  int close_code_ = -1;
  int refused_with_ = -1;
};

InstantRecord instant(int k, std::size_t n) {
  InstantRecord in;
  in.k = k;
  in.t = 0.1 * k;
  for (std::size_t i = 0; i < n; ++i) {
    in.agents.push_back(
        {core::Vec2(static_cast<double>(i), 0.1 * k), 0.0, core::Vec2::Zero(), core::Vec2::Zero()});
  }
  // Not stochastic, but long numbers: about 19 bytes an entry in the /channel/weights message.
  in.weights = core::sparse_of(core::Matrix::Constant(static_cast<Eigen::Index>(n),
                                                      static_cast<Eigen::Index>(n), 1.0 / 3.0));
  return in;
}

std::vector<TopicMessage> messages(const RunTopics& topics, int k, std::size_t n) {
  const InstantRecord in = instant(k, n);
  std::vector<core::Vec2> shifted;
  for (const AgentSample& a : in.agents) shifted.push_back(a.shifted());
  return topics.encode(in, shifted, {});
}

/// A client of `server` that has had its Server Info and Advertise and is subscribed to `topic`
/// under `id`.
std::unique_ptr<TestClient> subscriber(const LiveServer& server, const std::string& topic,
                                       std::uint32_t id) {
  auto client = std::make_unique<TestClient>(server.port());
  EXPECT_TRUE(client->wait_for_texts(2));
  client->subscribe(id, client->id_of(topic));
  client->sync();
  return client;
}

TEST(LiveServer, ANewClientGetsServerInfoThenTheChannelsOfTheRunInProgress) {
  LiveServer server(0, "otaform test");
  const RunTopics topics(2);
  server.begin_run("r1", topics);
  TestClient client(server.port());
  ASSERT_TRUE(client.wait_for_texts(2));
  const auto texts = client.texts();
  EXPECT_EQ(texts[0]["op"], "serverInfo");
  EXPECT_EQ(texts[0]["name"], "otaform test");
  ASSERT_EQ(texts[1]["op"], "advertise");
  ASSERT_EQ(texts[1]["channels"].size(), topics.channels().size());
  for (std::size_t c = 0; c < topics.channels().size(); ++c) {
    const json& advertised = texts[1]["channels"][c];
    const TopicSchema& schema = topics.schemas()[topics.channels()[c].schema];
    EXPECT_EQ(advertised["topic"], topics.channels()[c].topic);
    EXPECT_EQ(advertised["encoding"], "json");
    EXPECT_EQ(advertised["schemaName"], schema.name);
    EXPECT_EQ(advertised["schema"], schema.data);
    EXPECT_EQ(advertised["schemaEncoding"], "jsonschema");
  }
}

TEST(LiveServer, BeforeAnyRunAClientGetsAnEmptyAdvertise) {
  LiveServer server(0, "otaform test");
  server.publish(messages(RunTopics(2), 0, 2));  // no run yet: nowhere to go, and no harm
  TestClient client(server.port());
  ASSERT_TRUE(client.wait_for_texts(2));
  EXPECT_EQ(client.texts()[1], json({{"op", "advertise"}, {"channels", json::array()}}));
}

TEST(LiveServer, ASubscriberGetsEachMessageUnderItsSubscriptionIdAtTheInstantsTime) {
  LiveServer server(0, "otaform test");
  const RunTopics topics(2);
  server.begin_run("r1", topics);
  const auto client = subscriber(server, "/round", 7);
  for (int k = 0; k < 5; ++k) server.publish(messages(topics, k, 2));
  ASSERT_TRUE(client->wait_for_frames(5));
  const auto frames = client->frames();
  ASSERT_EQ(frames.size(), 5u);
  for (int k = 0; k < 5; ++k) {
    EXPECT_EQ(frames[k].subscription, 7u);
    EXPECT_EQ(frames[k].log_time_ns, log_time_ns(0.1 * k));
    EXPECT_EQ(frames[k].payload["k"], k);
  }
}

TEST(LiveServer, ALateSubscriberGetsTheChannelsLatestMessageAtOnceThenTheNewOnes) {
  LiveServer server(0, "otaform test");
  const RunTopics topics(3);
  server.begin_run("r1", topics);
  for (int k = 0; k < 4; ++k) server.publish(messages(topics, k, 3));
  const auto client = subscriber(server, "/formation", 0);
  ASSERT_TRUE(client->wait_for_frames(1));
  EXPECT_EQ(client->frames()[0].log_time_ns, log_time_ns(0.1 * 3));
  EXPECT_EQ(client->frames()[0].payload["poses"].size(), 3u);
  server.publish(messages(topics, 4, 3));
  ASSERT_TRUE(client->wait_for_frames(2));
  EXPECT_EQ(client->frames()[1].log_time_ns, log_time_ns(0.1 * 4));
}

TEST(LiveServer, ANextRunKeepsTheIdsOfItsSameChannelsAndReplacesTheOthers) {
  LiveServer server(0, "otaform test");
  server.begin_run("two", RunTopics(2));
  TestClient client(server.port());
  ASSERT_TRUE(client.wait_for_texts(2));
  const std::uint32_t round = client.id_of("/round");
  const std::uint32_t agent1 = client.id_of("/agent_1/pose");
  client.subscribe(1, round);
  client.subscribe(2, agent1);
  client.sync();
  const RunTopics one(1);
  server.begin_run("one", one);  // agent 1's channels go
  ASSERT_TRUE(client.wait_for_texts(4));
  const json gone = client.texts()[3];
  ASSERT_EQ(gone["op"], "unadvertise");
  EXPECT_EQ(gone["channelIds"], json({agent1, agent1 + 1, agent1 + 2}));
  server.publish(messages(one, 0, 1));
  ASSERT_TRUE(client.wait_for_frames(1));
  EXPECT_EQ(client.frames()[0].subscription, 1u);  // /round kept its id and its subscription
  server.begin_run("two again", RunTopics(2));     // they come back with the ids they had
  ASSERT_TRUE(client.wait_for_texts(5));
  const json back = client.texts()[4];
  ASSERT_EQ(back["op"], "advertise");
  ASSERT_EQ(back["channels"].size(), 3u);
  EXPECT_EQ(back["channels"][0]["topic"], "/agent_1/pose");
  EXPECT_EQ(back["channels"][0]["id"], agent1);
  EXPECT_EQ(client.ids_of("/round").size(), 1u);  // advertised once
}

TEST(LiveServer, WhatIsNotASubscriptionIsAnsweredWithAStatusAndTheConnectionStays) {
  LiveServer server(0, "otaform test");
  server.begin_run("r1", RunTopics(1));
  TestClient client(server.port());
  ASSERT_TRUE(client.wait_for_texts(2));
  client.send("not a message");  // a JSON string, not an object
  client.send({{"op", "setParameters"}, {"parameters", json::array()}});
  client.subscribe(0, 999);
  client.subscribe(1, client.id_of("/round"));
  client.subscribe(1, client.id_of("/formation"));
  client.send_binary(std::string("\x01\x00\x00\x00\x00", 5));
  client.send({{"op", "unsubscribe"}, {"subscriptionIds", {5}}});
  ASSERT_TRUE(client.wait_for_texts(8));
  const auto texts = client.texts();
  const auto status = [&](std::size_t i) {
    EXPECT_EQ(texts[i]["op"], "status") << texts[i];
    return std::pair{texts[i]["level"].get<int>(), texts[i]["message"].get<std::string>()};
  };
  EXPECT_EQ(status(2), std::pair(2, std::string("expected a JSON object with a string \"op\"")));
  EXPECT_EQ(status(3).first, 1);
  EXPECT_NE(status(3).second.find("setParameters"), std::string::npos);
  EXPECT_EQ(status(4), std::pair(1, std::string("channel 999 is not advertised; subscription 0 "
                                                "ignored")));
  EXPECT_EQ(status(5).first, 2);
  EXPECT_NE(status(5).second.find("subscription id 1 is in use"), std::string::npos);
  EXPECT_EQ(status(6).first, 1);
  EXPECT_NE(status(6).second.find("binary messages"), std::string::npos);
  EXPECT_EQ(status(7), std::pair(1, std::string("subscription 5 does not exist; unsubscribe "
                                                "ignored")));
}

TEST(LiveServer, AClientWithoutTheFoxgloveSubprotocolIsRefused) {
  LiveServer server(0, "otaform test");
  TestClient client(server.port(), false);
  for (int i = 0; i < 100 && client.refused_with() < 0; ++i) {
    std::this_thread::sleep_for(milliseconds(20));
  }
  EXPECT_EQ(client.refused_with(), 400);
  EXPECT_EQ(server.stats().connections, 0u);
}

TEST(LiveServer, APortInUseIsAnErrorNamingThePort) {
  LiveServer first(0, "otaform test");
  const std::string port = std::to_string(first.port());
  try {
    LiveServer second(first.port(), "otaform test");
    FAIL() << "a second server listened on port " << port;
  } catch (const LiveServerError& e) {
    EXPECT_NE(std::string(e.what()).find("TCP port " + port + ": "), std::string::npos) << e.what();
  }
  EXPECT_THROW(LiveServer::check_port(first.port()), LiveServerError);
}

TEST(LiveServer, CloseSendsWhatIsQueuedThenClosesTheConnectionGoingAway) {
  LiveServer server(0, "otaform test");
  const RunTopics topics(2);
  server.begin_run("r1", topics);
  const auto client = subscriber(server, "/round", 0);
  for (int k = 0; k < 50; ++k) server.publish(messages(topics, k, 2));
  server.close();
  for (int i = 0; i < 250 && client->close_code() < 0; ++i) {
    std::this_thread::sleep_for(milliseconds(20));
  }
  EXPECT_EQ(client->frames().size(), 50u);
  EXPECT_EQ(client->close_code(), 1001);  // going away
}

/// A client that speaks the handshake, subscribes to `topic` and then never reads: a socket with
/// a small receive buffer, written to by hand (client frames are masked, here with a zero key).
class StalledClient {
 public:
  StalledClient(std::uint16_t port, const std::string& topic) {
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    const int small = 4096;
    ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &small, sizeof small);
    sockaddr_in at{};
    at.sin_family = AF_INET;
    at.sin_port = htons(port);
    at.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    EXPECT_EQ(::connect(fd_, reinterpret_cast<const sockaddr*>(&at), sizeof at), 0);
    write_all(
        "GET / HTTP/1.1\r\nHost: 127.0.0.1\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
        "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n"
        "Sec-WebSocket-Protocol: foxglove.websocket.v1\r\n\r\n");
    std::string response;
    while (response.find("\r\n\r\n") == std::string::npos) response += read_some(1);
    EXPECT_NE(response.find(" 101 "), std::string::npos) << response;
    // Server Info, then Advertise: unmasked text frames.
    for (int i = 0; i < 2; ++i) {
      const json t = json::parse(read_frame());
      if (t["op"] != "advertise") continue;
      for (const json& c : t["channels"]) {
        if (c["topic"] == topic) channel_ = c["id"].get<std::uint32_t>();
      }
    }
    const std::string subscribe =
        json{{"op", "subscribe"}, {"subscriptions", {{{"id", 0}, {"channelId", channel_}}}}}.dump();
    EXPECT_LT(subscribe.size(), 126u);  // lengths are encoded minimally: one byte
    std::string frame = {'\x81', static_cast<char>(0x80 | subscribe.size())};
    frame += std::string(4, '\0') + subscribe;
    write_all(frame);
  }
  ~StalledClient() { ::close(fd_); }
  std::uint32_t channel() const { return channel_; }

 private:
  void write_all(const std::string& bytes) {
    for (std::size_t at = 0; at < bytes.size();) {
      const auto n = ::write(fd_, bytes.data() + at, bytes.size() - at);
      ASSERT_GT(n, 0);
      at += static_cast<std::size_t>(n);
    }
  }
  std::string read_some(std::size_t n) {
    std::string bytes(n, '\0');
    std::size_t got = 0;
    while (got < n) {
      const auto r = ::read(fd_, bytes.data() + got, n - got);
      if (r <= 0) break;
      got += static_cast<std::size_t>(r);
    }
    bytes.resize(got);
    return bytes;
  }
  std::string read_frame() {
    const std::string head = read_some(2);
    std::size_t length = static_cast<std::uint8_t>(head.at(1)) & 0x7f;
    if (length >= 126) {  // a u16 or a u64 length follows, big-endian
      const std::string l = read_some(length == 126 ? 2 : 8);
      length = 0;
      for (const char c : l) length = (length << 8) | static_cast<std::uint8_t>(c);
    }
    return read_some(length);
  }

  int fd_ = -1;
  std::uint32_t channel_ = 0;
};

TEST(LiveServer, AClientThatStopsReadingLosesItsOldestMessagesAndCostsNobodyElseAnything) {
  LiveServerLimits limits;
  limits.client_queue_bytes = std::size_t{4} << 20;
  limits.socket_bytes = std::size_t{64} << 10;
  LiveServer server(0, "otaform test", limits);
  constexpr std::size_t n = 50;  // H_k of 50 agents: about 48 kB a message
  const RunTopics topics(n);
  server.begin_run("r1", topics);
  StalledClient stalled(server.port(), "/channel/weights");
  const auto reader = subscriber(server, "/channel/weights", 3);
  // 24 MB in bursts the reader takes in before the next: more than the stalled client's socket
  // buffers and queue hold, while the reader's queue never fills.
  constexpr int kBursts = 10, kPerBurst = 50;
  for (int burst = 0; burst < kBursts; ++burst) {
    for (int i = 0; i < kPerBurst; ++i) server.publish(messages(topics, burst * kPerBurst + i, n));
    ASSERT_TRUE(reader->wait_for_frames(static_cast<std::size_t>((burst + 1) * kPerBurst)))
        << "burst " << burst << ": " << reader->frames().size() << " frames";
  }
  const auto frames = reader->frames();
  ASSERT_EQ(frames.size(), static_cast<std::size_t>(kBursts * kPerBurst));
  for (std::size_t k = 0; k < frames.size(); ++k) EXPECT_EQ(frames[k].payload["k"], k);
  const LiveServer::Stats stats = server.stats();
  EXPECT_GT(stats.dropped, 0u) << "sent " << stats.sent << ", stalled on channel "
                               << stalled.channel();
  EXPECT_LT(stats.dropped, static_cast<std::uint64_t>(kBursts * kPerBurst));
  EXPECT_EQ(stats.clients, 2u);
}

}  // namespace
}  // namespace otaform::output
