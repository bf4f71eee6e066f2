/* Command line of the Cyclone DDS interop peer (see cyclone_peer.c). */
#include <errno.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "tests/interop/cyclone_peer.h"

static const double kDefaultTimeoutS = 10.0;
static const int32_t kDefaultDisparityWrites = 20;
static const double kDefaultDisparityRateHz = 20.0;

static void PrintUsage(FILE* out) {
  fprintf(out,
          "usage: %s MODE --domain N --topic T [--timeout S] [--count K] [--config FILE]\n"
          "  MODE      send-grid | recv-grid | send-disparity | recv-disparity | recv-tf\n"
          "            | recv-graph\n"
          "  --domain  DDS domain id, 0..232\n"
          "  --topic   full DDS topic name, e.g. rt/obstacles/grid\n"
          "  --timeout seconds to wait for a match or a sample (default %.0f)\n"
          "  --count   samples to write or to check (default: send-disparity %d, others 1)\n"
          "  --rate    send-disparity: images a second, in (0, 1000] (default %.0f)\n"
          "  --config  Cyclone DDS XML configuration file (default: CYCLONEDDS_URI)\n"
          "  --live 1  recv-grid: accept any well-formed grid (a running service's): frame_id\n"
          "            set, data = width * height cells in -1..100, unit origin quaternion\n"
          "  --corrupt send one field wrong: header.frame_id | info.resolution | data (grid),\n"
          "            image.encoding | image.data | delta_d (disparity)\n"
          "  --node    recv-graph (required): the ROS 2 node to check, /namespace/name\n"
          "  --enclave recv-graph: the enclave its participant must announce (default /)\n",
          kProgram, kDefaultTimeoutS, (int)kDefaultDisparityWrites, kDefaultDisparityRateHz);
}

static bool UsageError(const char* message, const char* value) {
  if (value != NULL) {
    fprintf(stderr, "%s: %s: '%s'\n", kProgram, message, value);
  } else {
    fprintf(stderr, "%s: %s\n", kProgram, message);
  }
  PrintUsage(stderr);
  return false;
}

static bool ParseInt(const char* text, long min, long max, int32_t* out) {
  char* end = NULL;
  errno = 0;
  const long value = strtol(text, &end, 10);
  if (errno != 0 || end == text || *end != '\0' || value < min || value > max) {
    return false;
  }
  *out = (int32_t)value;
  return true;
}

/* A number in (0, max]. */
static bool ParsePositive(const char* text, double max, double* out) {
  char* end = NULL;
  errno = 0;
  const double value = strtod(text, &end);
  /* Written so that NaN fails too. */
  if (errno != 0 || end == text || *end != '\0' || !(value > 0.0 && value <= max)) {
    return false;
  }
  *out = value;
  return true;
}

bool ParseArgs(int argc, char** argv, PeerOptions* options) {
  options->domain = -1;
  options->topic = NULL;
  options->timeout_s = kDefaultTimeoutS;
  options->count = 0;
  options->config_path = NULL;
  options->corrupt = NULL;
  options->live = false;
  options->rate_hz = 0.0;
  options->node = NULL;
  options->enclave = "/";
  if (argc < 2) {
    return UsageError("missing MODE", NULL);
  }
  const char* mode = argv[1];
  if (strcmp(mode, "send-grid") == 0) {
    options->mode = kModeSendGrid;
  } else if (strcmp(mode, "recv-grid") == 0) {
    options->mode = kModeRecvGrid;
  } else if (strcmp(mode, "send-disparity") == 0) {
    options->mode = kModeSendDisparity;
  } else if (strcmp(mode, "recv-disparity") == 0) {
    options->mode = kModeRecvDisparity;
  } else if (strcmp(mode, "recv-tf") == 0) {
    options->mode = kModeRecvTf;
  } else if (strcmp(mode, "recv-graph") == 0) {
    options->mode = kModeRecvGraph;
  } else {
    return UsageError("unknown MODE", mode);
  }
  for (int i = 2; i < argc; i += 2) {
    const char* flag = argv[i];
    if (i + 1 >= argc) {
      return UsageError("missing value after", flag);
    }
    const char* value = argv[i + 1];
    if (strcmp(flag, "--domain") == 0) {
      if (!ParseInt(value, 0, 232, &options->domain)) {
        return UsageError("--domain must be an integer in 0..232", value);
      }
    } else if (strcmp(flag, "--topic") == 0) {
      if (value[0] == '\0') {
        return UsageError("--topic must not be empty", value);
      }
      options->topic = value;
    } else if (strcmp(flag, "--timeout") == 0) {
      if (!ParsePositive(value, 86400.0, &options->timeout_s)) {
        return UsageError("--timeout must be a number of seconds in (0, 86400]", value);
      }
    } else if (strcmp(flag, "--count") == 0) {
      if (!ParseInt(value, 1, 100000, &options->count)) {
        return UsageError("--count must be an integer in 1..100000", value);
      }
    } else if (strcmp(flag, "--rate") == 0) {
      if (!ParsePositive(value, 1000.0, &options->rate_hz)) {
        return UsageError("--rate must be a number of images a second in (0, 1000]", value);
      }
    } else if (strcmp(flag, "--config") == 0) {
      FILE* file = fopen(value, "r");
      if (file == NULL) {
        return UsageError("--config file cannot be opened", value);
      }
      fclose(file);
      options->config_path = value;
    } else if (strcmp(flag, "--corrupt") == 0) {
      options->corrupt = value;
    } else if (strcmp(flag, "--live") == 0) {
      if (strcmp(value, "1") != 0 && strcmp(value, "0") != 0) {
        return UsageError("--live takes 1 or 0", value);
      }
      options->live = value[0] == '1';
    } else if (strcmp(flag, "--node") == 0) {
      if (value[0] != '/' || value[strlen(value) - 1] == '/') {
        return UsageError("--node must be /namespace/name", value);
      }
      options->node = value;
    } else if (strcmp(flag, "--enclave") == 0) {
      options->enclave = value;
    } else {
      return UsageError("unknown option", flag);
    }
  }
  if (options->domain < 0) {
    return UsageError("--domain is required", NULL);
  }
  if (options->topic == NULL) {
    return UsageError("--topic is required", NULL);
  }
  if ((options->node != NULL) != (options->mode == kModeRecvGraph)) {
    return UsageError("--node is required by recv-graph and applies to it only", options->node);
  }
  if (options->corrupt != NULL) {
    static const char* const kGridFields[] = {"header.frame_id", "info.resolution", "data"};
    static const char* const kDisparityFields[] = {"image.encoding", "image.data", "delta_d"};
    const char* const* fields = IsGridMode(options->mode) ? kGridFields : kDisparityFields;
    bool known = false;
    for (int i = 0; i < 3; ++i) {
      known = known || strcmp(options->corrupt, fields[i]) == 0;
    }
    if (!IsSendMode(options->mode)) {
      return UsageError("--corrupt applies to the send modes only", options->corrupt);
    }
    if (!known) {
      return UsageError("--corrupt names no field this mode can corrupt", options->corrupt);
    }
  }
  if (options->rate_hz != 0.0 && options->mode != kModeSendDisparity) {
    return UsageError("--rate applies to send-disparity only", NULL);
  }
  if (options->rate_hz == 0.0) {
    options->rate_hz = kDefaultDisparityRateHz;
  }
  if (options->count == 0) {
    options->count = options->mode == kModeSendDisparity ? kDefaultDisparityWrites : 1;
  }
  return true;
}
