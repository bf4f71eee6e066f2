/* recv-graph mode of the Cyclone DDS interop peer: reads the ROS 2 graph
 * (ros_discovery_info, rmw_dds_common ParticipantEntitiesInfo) the way a
 * ROS 2 tool on another vendor does, and checks one node's announcement
 * against what Cyclone itself discovers: the reader and writer gids the node
 * lists must be exactly the GUIDs of the DCPSSubscription and
 * DCPSPublication samples of its participant (less the ros_discovery_info
 * writer), one of them on --topic, and the participant's USER_DATA must say
 * "enclave=<--enclave>;". Discovery arrives piece by piece, so the checks are
 * repeated until they pass or the deadline comes; then the last failure is
 * printed. */
#include <inttypes.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "dds/dds.h"
#include "rmw_dds_common/msg/ParticipantEntitiesInfo.h"
#include "tests/interop/cyclone_peer.h"

static const char kGraphTopic[] = "ros_discovery_info";
static const char kGraphType[] = "rmw_dds_common::msg::dds_::ParticipantEntitiesInfo_";
static const char kLabel[] = "ParticipantEntitiesInfo";
static const dds_duration_t kPollPeriod = DDS_MSECS(100);

/* Samples looked at per read; a test domain holds a handful. */
enum { kMaxSamples = 256, kMaxEndpoints = 64, kGidBytes = 16, kTextSize = 512 };

typedef struct {
  dds_entity_t info;          /* ros_discovery_info */
  dds_entity_t participants;  /* DCPSParticipant */
  dds_entity_t publications;  /* DCPSPublication */
  dds_entity_t subscriptions; /* DCPSSubscription */
} GraphReaders;

typedef struct {
  uint8_t gid[kGidBytes];
  char topic[128];
} Endpoint;

typedef struct {
  Endpoint items[kMaxEndpoints];
  int count;
} Endpoints;

/* What one look at the graph found, as text for the report. */
typedef struct {
  char why[kTextSize];
  char enclave[kTextSize];
} Verdict;

static void FormatGid(const uint8_t* gid, char out[2 * kGidBytes + 1]) {
  for (int i = 0; i < kGidBytes; ++i) {
    snprintf(out + 2 * i, 3, "%02x", gid[i]);
  }
}

/* "/xhmap/obstacles" -> "/xhmap" and "obstacles"; "/camera" -> "/" and "camera". */
static bool SplitNode(const char* node, char* ns, size_t ns_size, const char** name) {
  const char* slash = strrchr(node, '/');
  if (node[0] != '/' || slash == NULL || slash[1] == '\0') {
    return false;
  }
  const size_t ns_length = slash == node ? 1 : (size_t)(slash - node);
  if (ns_length >= ns_size) {
    return false;
  }
  memcpy(ns, node, ns_length);
  ns[ns_length] = '\0';
  *name = slash + 1;
  return true;
}

/* The alive endpoints of 'participant' that builtin reader 'reader' knows,
 * leaving out those on 'skip_topic' (may be NULL). False when there are more
 * than fit. */
static bool CollectEndpoints(dds_entity_t reader, const uint8_t* participant,
                             const char* skip_topic, Endpoints* out) {
  void* samples[kMaxSamples] = {NULL};
  dds_sample_info_t infos[kMaxSamples];
  const dds_return_t n =
      dds_read_mask(reader, samples, infos, kMaxSamples, kMaxSamples,
                    DDS_ANY_SAMPLE_STATE | DDS_ANY_VIEW_STATE | DDS_ALIVE_INSTANCE_STATE);
  out->count = 0;
  if (!DdsOk(n, "dds_read_mask (builtin endpoints)")) {
    return false;
  }
  bool fits = true;
  for (dds_return_t i = 0; i < n; ++i) {
    const dds_builtintopic_endpoint_t* e = samples[i];
    if (!infos[i].valid_data || memcmp(e->participant_key.v, participant, kGidBytes) != 0 ||
        (skip_topic != NULL && strcmp(e->topic_name, skip_topic) == 0)) {
      continue;
    }
    if (out->count == kMaxEndpoints) {
      fits = false;
      break;
    }
    Endpoint* slot = &out->items[out->count++];
    memcpy(slot->gid, e->key.v, kGidBytes);
    snprintf(slot->topic, sizeof slot->topic, "%s", e->topic_name);
  }
  if (n > 0) {
    DdsOk(dds_return_loan(reader, samples, n), "dds_return_loan");
  }
  return fits;
}

static bool HasGid(const Endpoints* found, const uint8_t* gid) {
  for (int i = 0; i < found->count; ++i) {
    if (memcmp(found->items[i].gid, gid, kGidBytes) == 0) {
      return true;
    }
  }
  return false;
}

static bool ListHasGid(const dds_sequence_rmw_dds_common_msg_dds__Gid_* listed,
                       const uint8_t* gid) {
  for (uint32_t i = 0; i < listed->_length; ++i) {
    if (memcmp(listed->_buffer[i].data, gid, kGidBytes) == 0) {
      return true;
    }
  }
  return false;
}

/* True when the node's 'listed' gids are exactly the GUIDs in 'found';
 * otherwise says which one differs in 'verdict'. */
static bool SameGids(const char* kind, const dds_sequence_rmw_dds_common_msg_dds__Gid_* listed,
                     const Endpoints* found, Verdict* verdict) {
  char text[2 * kGidBytes + 1];
  for (uint32_t i = 0; i < listed->_length; ++i) {
    if (!HasGid(found, listed->_buffer[i].data)) {
      FormatGid(listed->_buffer[i].data, text);
      snprintf(verdict->why, sizeof verdict->why,
               "%s_gid_seq[%" PRIu32 "] %s is no %s Cyclone discovered for the participant", kind,
               i, text, kind);
      return false;
    }
  }
  for (int i = 0; i < found->count; ++i) {
    if (!ListHasGid(listed, found->items[i].gid)) {
      FormatGid(found->items[i].gid, text);
      snprintf(verdict->why, sizeof verdict->why, "%s_gid_seq lacks %s %s on %s", kind, kind, text,
               found->items[i].topic);
      return false;
    }
  }
  if ((int)listed->_length != found->count) {
    snprintf(verdict->why, sizeof verdict->why, "%s_gid_seq lists %" PRIu32 " gids for %d %ss",
             kind, listed->_length, found->count, kind);
    return false;
  }
  return true;
}

/* The value of "enclave=" in the participant's USER_DATA ("enclave=/;"),
 * or false with the reason in 'verdict'. */
static bool ParticipantEnclave(dds_entity_t reader, const uint8_t* participant, Verdict* verdict) {
  void* samples[kMaxSamples] = {NULL};
  dds_sample_info_t infos[kMaxSamples];
  const dds_return_t n =
      dds_read_mask(reader, samples, infos, kMaxSamples, kMaxSamples,
                    DDS_ANY_SAMPLE_STATE | DDS_ANY_VIEW_STATE | DDS_ALIVE_INSTANCE_STATE);
  if (!DdsOk(n, "dds_read_mask (DCPSParticipant)")) {
    snprintf(verdict->why, sizeof verdict->why, "DCPSParticipant cannot be read");
    return false;
  }
  bool found = false;
  snprintf(verdict->why, sizeof verdict->why, "the participant is not discovered (yet)");
  for (dds_return_t i = 0; i < n && !found; ++i) {
    const dds_builtintopic_participant_t* p = samples[i];
    if (!infos[i].valid_data || memcmp(p->key.v, participant, kGidBytes) != 0) {
      continue;
    }
    found = true;
    void* value = NULL;
    size_t size = 0;
    char user_data[kTextSize] = "";
    if (dds_qget_userdata(p->qos, &value, &size) && value != NULL) {
      const size_t kept = size < sizeof user_data - 1 ? size : sizeof user_data - 1;
      memcpy(user_data, value, kept);
      user_data[kept] = '\0';
    }
    dds_free(value);
    /* "key=value;" pairs, as rmw writes them. */
    const char* start = strstr(user_data, "enclave=");
    if (start == NULL || (start != user_data && start[-1] != ';')) {
      snprintf(verdict->why, sizeof verdict->why, "USER_DATA \"%s\" has no enclave=", user_data);
      found = false;
      break;
    }
    start += strlen("enclave=");
    const char* end = strchr(start, ';');
    if (end == NULL) {
      snprintf(verdict->why, sizeof verdict->why, "USER_DATA \"%s\": enclave= ends without ';'",
               user_data);
      found = false;
      break;
    }
    snprintf(verdict->enclave, sizeof verdict->enclave, "%.*s", (int)(end - start), start);
  }
  if (n > 0) {
    DdsOk(dds_return_loan(reader, samples, n), "dds_return_loan");
  }
  return found;
}

static void PrintOk(const PeerOptions* options, const uint8_t* participant,
                    const Endpoints* writers, const Endpoints* readers, const char* enclave) {
  char text[2 * kGidBytes + 1];
  FormatGid(participant, text);
  printf("NODE %s participant %s enclave %s\n", options->node, text, enclave);
  for (int i = 0; i < writers->count; ++i) {
    FormatGid(writers->items[i].gid, text);
    printf("WRITER %s %s\n", text, writers->items[i].topic);
  }
  for (int i = 0; i < readers->count; ++i) {
    FormatGid(readers->items[i].gid, text);
    printf("READER %s %s\n", text, readers->items[i].topic);
  }
  printf(
      "OK %s %s: %d writer and %d reader gids are the endpoints discovered, on %s among "
      "them, enclave \"%s\"\n",
      kLabel, options->node, writers->count, readers->count, options->topic, enclave);
}

static bool OnTopic(const Endpoints* endpoints, const char* topic) {
  for (int i = 0; i < endpoints->count; ++i) {
    if (strcmp(endpoints->items[i].topic, topic) == 0) {
      return true;
    }
  }
  return false;
}

/* One look at the graph: kExitOk when every check passes (and the result is
 * printed), kExitMismatch when the node was announced but a check failed,
 * kExitTimeout when no announcement names the node (yet). */
static int LookOnce(const PeerOptions* options, const GraphReaders* readers, const char* ns,
                    const char* name, Verdict* verdict) {
  void* samples[kMaxSamples] = {NULL};
  dds_sample_info_t infos[kMaxSamples];
  const dds_return_t n = dds_read(readers->info, samples, infos, kMaxSamples, kMaxSamples);
  if (!DdsOk(n, "dds_read (ros_discovery_info)")) {
    return kExitDdsError;
  }
  /* The newest announcement naming the node wins: samples come oldest first. */
  const rmw_dds_common_msg_dds__ParticipantEntitiesInfo_* latest = NULL;
  const rmw_dds_common_msg_dds__NodeEntitiesInfo_* node = NULL;
  for (dds_return_t i = 0; i < n; ++i) {
    const rmw_dds_common_msg_dds__ParticipantEntitiesInfo_* info = samples[i];
    if (!infos[i].valid_data) continue;
    for (uint32_t k = 0; k < info->node_entities_info_seq._length; ++k) {
      const rmw_dds_common_msg_dds__NodeEntitiesInfo_* candidate =
          &info->node_entities_info_seq._buffer[k];
      if (strcmp(candidate->node_namespace, ns) == 0 && strcmp(candidate->node_name, name) == 0) {
        latest = info;
        node = candidate;
      }
    }
  }
  int result = kExitTimeout;
  snprintf(verdict->why, sizeof verdict->why, "no announcement of %s in %d sample(s)",
           options->node, (int)n);
  if (latest != NULL) {
    result = kExitMismatch;
    Endpoints writers;
    Endpoints endpoints_read;
    const uint8_t* participant = latest->gid.data;
    if (!ParticipantEnclave(readers->participants, participant, verdict)) {
      /* verdict says why */
    } else if (strcmp(verdict->enclave, options->enclave) != 0) {
      snprintf(verdict->why, sizeof verdict->why, "enclave: expected \"%.200s\", got \"%.200s\"",
               options->enclave, verdict->enclave);
    } else if (!CollectEndpoints(readers->publications, participant, kGraphTopic, &writers) ||
               !CollectEndpoints(readers->subscriptions, participant, NULL, &endpoints_read)) {
      snprintf(verdict->why, sizeof verdict->why, "more than %d endpoints", kMaxEndpoints);
    } else if (SameGids("writer", &node->writer_gid_seq, &writers, verdict) &&
               SameGids("reader", &node->reader_gid_seq, &endpoints_read, verdict)) {
      if (OnTopic(&writers, options->topic) || OnTopic(&endpoints_read, options->topic)) {
        PrintOk(options, participant, &writers, &endpoints_read, verdict->enclave);
        result = kExitOk;
      } else {
        snprintf(verdict->why, sizeof verdict->why, "the node has no endpoint on %s",
                 options->topic);
      }
    }
  }
  if (n > 0 && !DdsOk(dds_return_loan(readers->info, samples, n), "dds_return_loan")) {
    return kExitDdsError;
  }
  return result;
}

/* The readers of recv-graph: ros_discovery_info with the QoS rmw reads it
 * with (reliable, transient local; it keeps all, a few suffice here), and the
 * three builtin topics. */
static int CreateGraphReaders(dds_entity_t participant, GraphReaders* readers) {
  if (strcmp(rmw_dds_common_msg_dds__ParticipantEntitiesInfo__desc.m_typename, kGraphType) != 0) {
    fprintf(stderr, "%s: generated type name is '%s', expected '%s'\n", kProgram,
            rmw_dds_common_msg_dds__ParticipantEntitiesInfo__desc.m_typename, kGraphType);
    return kExitDdsError;
  }
  const dds_entity_t topic = dds_create_topic(
      participant, &rmw_dds_common_msg_dds__ParticipantEntitiesInfo__desc, kGraphTopic, NULL, NULL);
  if (!DdsOk(topic, "dds_create_topic (ros_discovery_info)")) {
    return kExitDdsError;
  }
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_durability(qos, DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 32);
  const dds_data_representation_id_t xcdr1 = DDS_DATA_REPRESENTATION_XCDR1;
  dds_qset_data_representation(qos, 1, &xcdr1);
  readers->info = dds_create_reader(participant, topic, qos, NULL);
  dds_delete_qos(qos);
  readers->participants =
      dds_create_reader(participant, DDS_BUILTIN_TOPIC_DCPSPARTICIPANT, NULL, NULL);
  readers->publications =
      dds_create_reader(participant, DDS_BUILTIN_TOPIC_DCPSPUBLICATION, NULL, NULL);
  readers->subscriptions =
      dds_create_reader(participant, DDS_BUILTIN_TOPIC_DCPSSUBSCRIPTION, NULL, NULL);
  if (!DdsOk(readers->info, "dds_create_reader (ros_discovery_info)") ||
      !DdsOk(readers->participants, "dds_create_reader (DCPSParticipant)") ||
      !DdsOk(readers->publications, "dds_create_reader (DCPSPublication)") ||
      !DdsOk(readers->subscriptions, "dds_create_reader (DCPSSubscription)")) {
    return kExitDdsError;
  }
  return kExitOk;
}

int ReceiveGraph(const PeerOptions* options, const Peer* peer) {
  char ns[kTextSize];
  const char* name = NULL;
  if (!SplitNode(options->node, ns, sizeof ns, &name)) {
    fprintf(stderr, "%s: --node '%s' is not /namespace/name\n", kProgram, options->node);
    return kExitUsage;
  }
  GraphReaders readers;
  const int created = CreateGraphReaders(peer->participant, &readers);
  if (created != kExitOk) {
    return created;
  }
  printf("READY %s reader on %s for %s\n", kLabel, kGraphTopic, options->node);
  const dds_time_t deadline = Deadline(options->timeout_s);
  Verdict verdict = {"", ""};
  for (;;) {
    const int result = LookOnce(options, &readers, ns, name, &verdict);
    if (result == kExitOk || result == kExitDdsError) {
      return result;
    }
    if (dds_time() >= deadline) {
      printf("%s %s %s: %s (after %g s)\n", result == kExitMismatch ? "MISMATCH" : "TIMEOUT",
             kLabel, options->node, verdict.why, options->timeout_s);
      return result;
    }
    dds_sleepfor(kPollPeriod);
  }
}
