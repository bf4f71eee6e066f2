/* Cyclone DDS peer for the interop tests.
 *
 *   xhmap_cyclone_peer MODE --domain N --topic T [--timeout S] [--count K] [--config FILE]
 *                      [--corrupt FIELD]
 *
 * MODE is one of
 *   send-grid       writes K OccupancyGrid samples (default 1) with the "map" QoS
 *                   (reliable, transient local, keep last 1), then waits for a
 *                   reader to match and acknowledge them;
 *   recv-grid       reads K grids (default 1) with the "map" QoS, so a grid
 *                   written before it started is delivered too;
 *   send-disparity  waits for a reader, then writes K DisparityImage samples
 *                   (default 20) 50 ms apart with the "sensor_data" QoS
 *                   (best effort, volatile, keep last 5);
 *   recv-disparity  reads K disparity images (default 1) with "sensor_data";
 *   recv-tf         reads K TFMessage samples (default 1) with the "map" QoS,
 *                   as tf2 listeners read rt/tf_static, and prints each
 *                   transform (a TF line; no pattern to check against).
 *   recv-graph      reads the ROS 2 graph (ros_discovery_info) and checks that
 *                   --node NS/NAME is announced with exactly the endpoints
 *                   Cyclone discovers for its participant, one of them on T,
 *                   and that the participant's USER_DATA names --enclave
 *                   (default "/"); see cyclone_peer_graph.c.
 * Every sample is built from, or checked field by field against,
 * interop_pattern.h. Senders linger 1 s after their last write so the data
 * can drain before the participant is deleted. --corrupt FIELD makes a sender
 * change one field away from the pattern, to prove that a receiver (of any
 * vendor) notices: header.frame_id, info.resolution or data for grids,
 * image.encoding, image.data or delta_d for disparity images.
 *
 * stdout carries one line per event (READY, MATCHED, WROTE, OK, MISMATCH,
 * TIMEOUT, TF); errors go to stderr. Exit status: 0 success, 1 a field differs
 * from the pattern, 2 bad arguments, 3 timeout (no sample or no matching
 * reader), 4 a DDS call failed.
 *
 * Networking comes from the Cyclone configuration: CYCLONEDDS_URI, or
 * --config FILE, which takes precedence.
 */
#include <inttypes.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dds/dds.h"
#include "tests/interop/cyclone_peer.h"
#include "tests/interop/interop_pattern.h"

const char kProgram[] = "xhmap_cyclone_peer";
const dds_duration_t kLinger = DDS_SECS(1);
static const dds_duration_t kReliableMaxBlocking = DDS_MSECS(100);

static const char* TypeLabel(PeerMode mode) {
  if (mode == kModeRecvTf) return "TFMessage";
  return IsGridMode(mode) ? "OccupancyGrid" : "DisparityImage";
}

static const char kTfTypeName[] = "tf2_msgs::msg::dds_::TFMessage_";

/* One TF line per transform, then OK with the count. */
static void PrintTransforms(const tf2_msgs_msg_dds__TFMessage_* m, const char* topic) {
  for (uint32_t i = 0; i < m->transforms._length; ++i) {
    const geometry_msgs_msg_dds__TransformStamped_* t = &m->transforms._buffer[i];
    const geometry_msgs_msg_dds__Vector3_* v = &t->transform.translation;
    const geometry_msgs_msg_dds__Quaternion_* q = &t->transform.rotation;
    printf("TF parent=%s child=%s t=%.9f,%.9f,%.9f q=%.9f,%.9f,%.9f,%.9f\n", t->header.frame_id,
           t->child_frame_id, v->x, v->y, v->z, q->x, q->y, q->z, q->w);
  }
  printf("OK TFMessage %" PRIu32 " transform(s) on %s\n", m->transforms._length, topic);
}

/* ---------------------------------------------------------------- DDS setup */

bool DdsOk(dds_return_t rc, const char* what) {
  if (rc >= 0) {
    return true;
  }
  fprintf(stderr, "%s: %s failed: %s (%" PRId32 ")\n", kProgram, what, dds_strretcode(rc), rc);
  return false;
}

/* The ROS 2 "map" and "sensor_data" profiles, with plain XCDR1 as ROS 2 and
 * Fast DDS 2.9 use it. */
static dds_qos_t* CreateQos(PeerMode mode) {
  dds_qos_t* qos = dds_create_qos();
  if (UsesMapQos(mode)) {
    dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, kReliableMaxBlocking);
    dds_qset_durability(qos, DDS_DURABILITY_TRANSIENT_LOCAL);
    /* tf_static has no key and one sample per writer: keep last 1 would let
     * the second writer's transforms replace the first's before they are
     * taken. tf2's static listener keeps 100. */
    dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, mode == kModeRecvTf ? 100 : 1);
  } else {
    dds_qset_reliability(qos, DDS_RELIABILITY_BEST_EFFORT, 0);
    dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
    dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 5);
  }
  const dds_data_representation_id_t xcdr1 = DDS_DATA_REPRESENTATION_XCDR1;
  dds_qset_data_representation(qos, 1, &xcdr1);
  return qos;
}

static int CreatePeer(const PeerOptions* options, Peer* peer) {
  if (options->config_path != NULL) {
    const size_t size = strlen(options->config_path) + sizeof "file://";
    char* uri = malloc(size);
    if (uri == NULL) {
      fprintf(stderr, "%s: out of memory\n", kProgram);
      return kExitDdsError;
    }
    snprintf(uri, size, "file://%s", options->config_path);
    const dds_entity_t domain = dds_create_domain((dds_domainid_t)options->domain, uri);
    free(uri);
    if (!DdsOk(domain, "dds_create_domain (--config)")) {
      return kExitDdsError;
    }
  }
  peer->participant = dds_create_participant((dds_domainid_t)options->domain, NULL, NULL);
  if (!DdsOk(peer->participant, "dds_create_participant")) {
    return kExitDdsError;
  }
  if (options->mode == kModeRecvGraph) {
    return kExitOk; /* its readers are its own (cyclone_peer_graph.c) */
  }

  const dds_topic_descriptor_t* descriptor = &stereo_msgs_msg_dds__DisparityImage__desc;
  const char* type_name = XHMAP_INTEROP_DISPARITY_TYPE_NAME;
  if (IsGridMode(options->mode)) {
    descriptor = &nav_msgs_msg_dds__OccupancyGrid__desc;
    type_name = XHMAP_INTEROP_GRID_TYPE_NAME;
  } else if (options->mode == kModeRecvTf) {
    descriptor = &tf2_msgs_msg_dds__TFMessage__desc;
    type_name = kTfTypeName;
  }
  /* Matching with other vendors goes by this name; a generator that spelled
   * it differently would silently never match. */
  if (strcmp(descriptor->m_typename, type_name) != 0) {
    fprintf(stderr, "%s: generated type name is '%s', expected '%s'\n", kProgram,
            descriptor->m_typename, type_name);
    return kExitDdsError;
  }
  const dds_entity_t topic =
      dds_create_topic(peer->participant, descriptor, options->topic, NULL, NULL);
  if (!DdsOk(topic, "dds_create_topic")) {
    return kExitDdsError;
  }

  dds_qos_t* qos = CreateQos(options->mode);
  if (IsSendMode(options->mode)) {
    peer->endpoint = dds_create_writer(peer->participant, topic, qos, NULL);
  } else {
    peer->endpoint = dds_create_reader(peer->participant, topic, qos, NULL);
  }
  dds_delete_qos(qos);
  if (!DdsOk(peer->endpoint,
             IsSendMode(options->mode) ? "dds_create_writer" : "dds_create_reader")) {
    return kExitDdsError;
  }

  peer->waitset = dds_create_waitset(peer->participant);
  if (!DdsOk(peer->waitset, "dds_create_waitset")) {
    return kExitDdsError;
  }
  if (IsSendMode(options->mode)) {
    if (!DdsOk(dds_set_status_mask(peer->endpoint, DDS_PUBLICATION_MATCHED_STATUS),
               "dds_set_status_mask") ||
        !DdsOk(dds_waitset_attach(peer->waitset, peer->endpoint, peer->endpoint),
               "dds_waitset_attach")) {
      return kExitDdsError;
    }
  } else {
    const dds_entity_t condition = dds_create_readcondition(peer->endpoint, DDS_ANY_STATE);
    if (!DdsOk(condition, "dds_create_readcondition") ||
        !DdsOk(dds_waitset_attach(peer->waitset, condition, condition), "dds_waitset_attach")) {
      return kExitDdsError;
    }
  }
  return kExitOk;
}

dds_time_t Deadline(double timeout_s) { return dds_time() + (dds_duration_t)(timeout_s * 1e9); }

int WaitForReader(const PeerOptions* options, const Peer* peer, dds_time_t deadline) {
  for (;;) {
    dds_publication_matched_status_t status;
    /* Reading the status also resets its trigger, so the waitset sleeps again. */
    if (!DdsOk(dds_get_publication_matched_status(peer->endpoint, &status),
               "dds_get_publication_matched_status")) {
      return kExitDdsError;
    }
    if (status.current_count > 0) {
      printf("MATCHED %" PRIu32 " reader(s) on %s\n", status.current_count, options->topic);
      return kExitOk;
    }
    if (dds_time() >= deadline) {
      printf("TIMEOUT no %s reader matched on %s within %g s\n", TypeLabel(options->mode),
             options->topic, options->timeout_s);
      return kExitTimeout;
    }
    if (!DdsOk(dds_waitset_wait_until(peer->waitset, NULL, 0, deadline),
               "dds_waitset_wait_until")) {
      return kExitDdsError;
    }
  }
}

/* ---------------------------------------------------------------- checking */

bool ExpectInt(const char* type, const char* field, long long expected, long long got) {
  if (expected == got) {
    return true;
  }
  printf("MISMATCH %s %s: expected %lld, got %lld\n", type, field, expected, got);
  return false;
}

bool ExpectFloat(const char* type, const char* field, float expected, float got) {
  if (expected == got) {
    return true;
  }
  printf("MISMATCH %s %s: expected %.9g, got %.9g\n", type, field, (double)expected, (double)got);
  return false;
}

bool ExpectDouble(const char* type, const char* field, double expected, double got) {
  if (expected == got) {
    return true;
  }
  printf("MISMATCH %s %s: expected %.17g, got %.17g\n", type, field, expected, got);
  return false;
}

bool ExpectString(const char* type, const char* field, const char* expected, const char* got) {
  if (got != NULL && strcmp(expected, got) == 0) {
    return true;
  }
  printf("MISMATCH %s %s: expected \"%s\", got %s%s%s\n", type, field, expected,
         got != NULL ? "\"" : "", got != NULL ? got : "(null)", got != NULL ? "\"" : "");
  return false;
}

bool ExpectHeader(const char* type, const char* prefix,
                  const struct std_msgs_msg_dds__Header_* header, int32_t sec, uint32_t nanosec,
                  const char* frame_id) {
  char field[64];
  snprintf(field, sizeof field, "%sstamp.sec", prefix);
  if (!ExpectInt(type, field, sec, header->stamp.sec)) {
    return false;
  }
  snprintf(field, sizeof field, "%sstamp.nanosec", prefix);
  if (!ExpectInt(type, field, nanosec, header->stamp.nanosec)) {
    return false;
  }
  snprintf(field, sizeof field, "%sframe_id", prefix);
  return ExpectString(type, field, frame_id, header->frame_id);
}

/* ---------------------------------------------------------------- modes */

static int Receive(const PeerOptions* options, const Peer* peer) {
  printf("READY %s reader on %s\n", TypeLabel(options->mode), options->topic);
  const dds_time_t deadline = Deadline(options->timeout_s);
  int32_t checked = 0;
  while (checked < options->count) {
    void* samples[1] = {NULL};
    dds_sample_info_t info;
    /* A NULL buffer makes dds_take loan the sample; the loan is returned below. */
    const dds_return_t taken = dds_take(peer->endpoint, samples, &info, 1, 1);
    if (!DdsOk(taken, "dds_take")) {
      return kExitDdsError;
    }
    if (taken == 0) {
      if (dds_time() >= deadline) {
        dds_subscription_matched_status_t status;
        const dds_return_t rc = dds_get_subscription_matched_status(peer->endpoint, &status);
        printf("TIMEOUT %s: %d of %d sample(s) on %s within %g s (matched writers: %s%" PRIu32
               ")\n",
               TypeLabel(options->mode), (int)checked, (int)options->count, options->topic,
               options->timeout_s, rc < 0 ? "unknown " : "", rc < 0 ? 0u : status.current_count);
        return kExitTimeout;
      }
      if (!DdsOk(dds_waitset_wait_until(peer->waitset, NULL, 0, deadline),
                 "dds_waitset_wait_until")) {
        return kExitDdsError;
      }
      continue;
    }
    int verdict = kExitOk;
    /* Samples without valid data only signal a state change (e.g. the writer left). */
    if (info.valid_data) {
      ++checked;
      const bool last = checked == options->count;
      if (options->mode == kModeRecvTf) {
        PrintTransforms(samples[0], options->topic);
      } else if (IsGridMode(options->mode)) {
        const nav_msgs_msg_dds__OccupancyGrid_* grid = samples[0];
        if (options->live) {
          if (!CheckLiveGrid(grid, options->topic)) verdict = kExitMismatch;
        } else if (!CheckGrid(grid)) {
          verdict = kExitMismatch;
        } else if (last) {
          PrintGridOk(grid, options->topic, checked);
        }
      } else {
        const stereo_msgs_msg_dds__DisparityImage_* disparity = samples[0];
        if (!CheckDisparity(disparity)) {
          verdict = kExitMismatch;
        } else if (last) {
          PrintDisparityOk(disparity, options->topic, checked);
        }
      }
    }
    if (!DdsOk(dds_return_loan(peer->endpoint, samples, taken), "dds_return_loan")) {
      return kExitDdsError;
    }
    if (verdict != kExitOk) {
      return verdict;
    }
  }
  return kExitOk;
}

int main(int argc, char** argv) {
  /* One line per event, visible at once to a parent reading a pipe. */
  setvbuf(stdout, NULL, _IOLBF, 0);
  PeerOptions options;
  if (!ParseArgs(argc, argv, &options)) {
    return kExitUsage;
  }
  Peer peer = {0, 0, 0};
  int result = CreatePeer(&options, &peer);
  if (result == kExitOk) {
    switch (options.mode) {
      case kModeSendGrid:
        result = SendGrid(&options, &peer);
        break;
      case kModeSendDisparity:
        result = SendDisparity(&options, &peer);
        break;
      case kModeRecvGrid:
      case kModeRecvDisparity:
      case kModeRecvTf:
        result = Receive(&options, &peer);
        break;
      case kModeRecvGraph:
        result = ReceiveGraph(&options, &peer);
        break;
    }
  }
  /* Deletes every entity this process created, domains included. */
  if (!DdsOk(dds_delete(DDS_CYCLONEDDS_HANDLE), "dds_delete") && result == kExitOk) {
    result = kExitDdsError;
  }
  return result;
}
