// The C ABI of xhmap_listener.h over the project's DDS layer: one typed
// Reader per listener, samples flattened by listener_conversions.

#include "clients/python/native/xhmap_listener.h"

#include <chrono>
#include <cstdio>
#include <cstring>
#include <exception>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "clients/python/native/listener_conversions.h"
#include "services/common/dds/endpoints.h"
#include "services/common/dds/environment.h"
#include "services/common/dds/participant.h"
#include "services/common/dds/ros_graph.h"
#include "services/common/dds/topic_limits.h"

// The opaque handle: a reader of one topic. The typed listeners below
// derive from it; the take functions find theirs by dynamic_cast.
struct xhmap_listener {
  virtual ~xhmap_listener() = default;
  virtual int32_t MatchedWriters() const = 0;
  virtual void Dropped(std::uint64_t& malformed, std::uint64_t& oversized) const = 0;
  std::string topic;
};

namespace xhmap::listener {

namespace {

// The longest single wait of a take without limit [ms]; it then waits again.
constexpr int kUnlimitedWaitSliceMs = 1000;

// A participant and the ROS 2 node "/xhmap/listener" that lists its readers.
struct ListenerParticipant {
  explicit ListenerParticipant(const dds::ParticipantOptions& options)
      : participant(options), graph(participant, dds::NodeNamespace(""), "listener") {}
  dds::Participant participant;
  dds::RosGraph graph;
};

// Listeners with equal (domain, transport profile, profiles file, discovery)
// share a participant; it is deleted with the last listener that holds it.
std::shared_ptr<dds::Participant> AcquireParticipant(const dds::ParticipantOptions& options) {
  using Key = std::tuple<int, std::string, std::string, bool, std::vector<std::string>>;
  static std::mutex mutex;
  static std::map<Key, std::weak_ptr<dds::Participant>> pool;
  std::lock_guard<std::mutex> lock(mutex);
  std::weak_ptr<dds::Participant>& slot =
      pool[Key{options.domain_id, options.transport_profile, options.profiles_file,
               options.discovery_off, options.initial_peers}];
  if (auto shared = slot.lock()) return shared;
  auto owner = std::make_shared<ListenerParticipant>(options);
  // Shares ownership of the pair: the graph lives as long as the participant.
  std::shared_ptr<dds::Participant> created(owner, &owner->participant);
  slot = created;
  return created;
}

// The default size limit of each kind [bytes].
std::uint32_t DefaultMaxSampleBytes(int32_t kind) {
  switch (kind) {
    case XHMAP_LISTENER_GRID:
      return dds::kGridMaxSampleBytes;
    case XHMAP_LISTENER_TRACKS:
      return dds::kTracksMaxSampleBytes;
    case XHMAP_LISTENER_IMU:
      return dds::kImuMaxSampleBytes;
    default:
      return dds::kDiagnosticsMaxSampleBytes;
  }
}

template <typename PubSubType, typename Sample>
class TypedListener final : public xhmap_listener {
 public:
  using View = decltype(Sample::view);

  TypedListener(std::shared_ptr<dds::Participant> participant, const std::string& topic_name,
                const std::string& qos_profile, std::uint32_t max_sample_bytes)
      : participant_(std::move(participant)),
        reader_(*participant_, topic_name, qos_profile, dds::SampleLimit(max_sample_bytes)) {
    topic = topic_name;
  }

  int32_t MatchedWriters() const override { return reader_.matched_writers(); }
  void Dropped(std::uint64_t& malformed, std::uint64_t& oversized) const override {
    malformed = reader_.malformed();
    oversized = reader_.oversized();
  }

  int32_t Take(int32_t timeout_ms, const View** out) {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
    for (;;) {
      if (reader_.Take(sample_.message)) {
        Flatten(sample_);
        *out = &sample_.view;
        return XHMAP_LISTENER_OK;
      }
      if (timeout_ms == 0) return XHMAP_LISTENER_TIMEOUT;
      std::chrono::milliseconds wait(kUnlimitedWaitSliceMs);
      if (timeout_ms > 0) {
        const auto left = deadline - std::chrono::steady_clock::now();
        if (left <= std::chrono::steady_clock::duration::zero()) return XHMAP_LISTENER_TIMEOUT;
        // Rounded up, so the last wait does not end just before the deadline.
        wait = std::chrono::ceil<std::chrono::milliseconds>(left);
      }
      reader_.Wait(wait);
    }
  }

 private:
  // Declared first: the reader must go before the participant it uses.
  std::shared_ptr<dds::Participant> participant_;
  dds::Reader<PubSubType> reader_;
  std::mutex mutex_;
  Sample sample_;
};

using GridListener = TypedListener<nav_msgs::msg::dds_::OccupancyGrid_PubSubType, GridSample>;
using TracksListener = TypedListener<xhmap_msgs::msg::dds_::ObstacleArray_PubSubType, TracksSample>;
using DiagnosticsListener =
    TypedListener<diagnostic_msgs::msg::dds_::DiagnosticArray_PubSubType, DiagnosticsSample>;
using ImuListener = TypedListener<sensor_msgs::msg::dds_::Imu_PubSubType, ImuSample>;

std::string OrDefault(const char* text, const char* fallback) {
  return text != nullptr && *text != '\0' ? std::string(text) : std::string(fallback);
}

void WriteError(char* error, std::size_t error_size, const std::string& message) {
  if (error == nullptr || error_size == 0) return;
  std::snprintf(error, error_size, "%s", message.c_str());
}

xhmap_listener* Create(int32_t kind, int32_t domain_id, const char* ros_namespace,
                       const char* transport_profile, const char* profiles_file,
                       std::uint32_t max_sample_bytes) {
  if (domain_id < -1) {
    throw std::invalid_argument("domain id " + std::to_string(domain_id) +
                                ": expected 0..232, or -1 for ROS_DOMAIN_ID");
  }
  const dds::ParticipantOptions options = dds::RosParticipantOptions(
      dds::ReadRosEnvironment(), domain_id, OrDefault(transport_profile, dds::kDefaultTransport),
      OrDefault(profiles_file, ""), "xhmap_listener", dds::SecurityConfig{"/xhmap/listener", ""});
  const std::string ns = OrDefault(ros_namespace, "");
  const std::uint32_t max_bytes =
      max_sample_bytes > 0 ? max_sample_bytes : DefaultMaxSampleBytes(kind);
  switch (kind) {
    case XHMAP_LISTENER_GRID:
      return new GridListener(AcquireParticipant(options), dds::TopicName(ns, "obstacles/grid"),
                              "map", max_bytes);
    case XHMAP_LISTENER_TRACKS:
      return new TracksListener(AcquireParticipant(options), dds::TopicName(ns, "obstacles/tracks"),
                                "default", max_bytes);
    case XHMAP_LISTENER_DIAGNOSTICS:
      return new DiagnosticsListener(AcquireParticipant(options), dds::TopicName(ns, "diagnostics"),
                                     "default", max_bytes);
    case XHMAP_LISTENER_IMU:
      return new ImuListener(AcquireParticipant(options), dds::TopicName(ns, "tilt/imu"),
                             "sensor_data", max_bytes);
    default:
      throw std::invalid_argument("unknown listener kind " + std::to_string(kind) +
                                  " (expected 0 grid, 1 tracks, 2 diagnostics, 3 imu)");
  }
}

template <typename Listener, typename View>
int32_t TakeAs(xhmap_listener* listener, int32_t timeout_ms, const View** sample) {
  if (sample == nullptr) return XHMAP_LISTENER_INVALID_ARGUMENT;
  *sample = nullptr;
  if (listener == nullptr) return XHMAP_LISTENER_INVALID_ARGUMENT;
  auto* typed = dynamic_cast<Listener*>(listener);
  if (typed == nullptr) return XHMAP_LISTENER_WRONG_KIND;
  try {
    return typed->Take(timeout_ms, sample);
  } catch (const std::exception& e) {
    dds::Log().Warn("listener_take", std::string("xhmap_listener: take failed: ") + e.what());
    return XHMAP_LISTENER_ERROR;
  }
}

}  // namespace

}  // namespace xhmap::listener

extern "C" {

int32_t xhmap_listener_api_version(void) { return XHMAP_LISTENER_API_VERSION; }

size_t xhmap_listener_struct_size(const char* name) {
  static const std::pair<const char*, size_t> kSizes[] = {
      {"time", sizeof(xhmap_listener_time)},
      {"header", sizeof(xhmap_listener_header)},
      {"grid", sizeof(xhmap_listener_grid)},
      {"obstacle", sizeof(xhmap_listener_obstacle)},
      {"tracks", sizeof(xhmap_listener_tracks)},
      {"key_value", sizeof(xhmap_listener_key_value)},
      {"diagnostic_status", sizeof(xhmap_listener_diagnostic_status)},
      {"diagnostics", sizeof(xhmap_listener_diagnostics)},
      {"imu", sizeof(xhmap_listener_imu)},
  };
  if (name == nullptr) return 0;
  for (const auto& entry : kSizes) {
    if (std::strcmp(entry.first, name) == 0) return entry.second;
  }
  return 0;
}

xhmap_listener* xhmap_listener_create(int32_t kind, int32_t domain_id, const char* ros_namespace,
                                      const char* transport_profile, const char* profiles_file,
                                      char* error, size_t error_size) {
  return xhmap_listener_create_limited(kind, domain_id, ros_namespace, transport_profile,
                                       profiles_file, 0, error, error_size);
}

xhmap_listener* xhmap_listener_create_limited(int32_t kind, int32_t domain_id,
                                              const char* ros_namespace,
                                              const char* transport_profile,
                                              const char* profiles_file, uint32_t max_sample_bytes,
                                              char* error, size_t error_size) {
  try {
    xhmap_listener* listener = xhmap::listener::Create(
        kind, domain_id, ros_namespace, transport_profile, profiles_file, max_sample_bytes);
    xhmap::listener::WriteError(error, error_size, "");
    return listener;
  } catch (const std::exception& e) {
    xhmap::listener::WriteError(error, error_size, e.what());
  } catch (...) {
    xhmap::listener::WriteError(error, error_size, "unknown error");
  }
  return nullptr;
}

void xhmap_listener_destroy(xhmap_listener* listener) {
  try {
    delete listener;
  } catch (...) {
    // A destructor of the DDS layer threw; nothing sensible is left to do.
  }
}

const char* xhmap_listener_topic_name(const xhmap_listener* listener) {
  return listener != nullptr ? listener->topic.c_str() : "";
}

int32_t xhmap_listener_matched_writers(const xhmap_listener* listener) {
  return listener != nullptr ? listener->MatchedWriters() : -1;
}

int32_t xhmap_listener_dropped(const xhmap_listener* listener, uint64_t* malformed,
                               uint64_t* oversized) {
  if (listener == nullptr) return XHMAP_LISTENER_INVALID_ARGUMENT;
  std::uint64_t m = 0, o = 0;
  listener->Dropped(m, o);
  if (malformed != nullptr) *malformed = m;
  if (oversized != nullptr) *oversized = o;
  return XHMAP_LISTENER_OK;
}

int32_t xhmap_listener_take_grid(xhmap_listener* listener, int32_t timeout_ms,
                                 const xhmap_listener_grid** sample) {
  return xhmap::listener::TakeAs<xhmap::listener::GridListener>(listener, timeout_ms, sample);
}

int32_t xhmap_listener_take_tracks(xhmap_listener* listener, int32_t timeout_ms,
                                   const xhmap_listener_tracks** sample) {
  return xhmap::listener::TakeAs<xhmap::listener::TracksListener>(listener, timeout_ms, sample);
}

int32_t xhmap_listener_take_diagnostics(xhmap_listener* listener, int32_t timeout_ms,
                                        const xhmap_listener_diagnostics** sample) {
  return xhmap::listener::TakeAs<xhmap::listener::DiagnosticsListener>(listener, timeout_ms,
                                                                       sample);
}

int32_t xhmap_listener_take_imu(xhmap_listener* listener, int32_t timeout_ms,
                                const xhmap_listener_imu** sample) {
  return xhmap::listener::TakeAs<xhmap::listener::ImuListener>(listener, timeout_ms, sample);
}

}  // extern "C"
