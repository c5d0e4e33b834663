// SPDX-License-Identifier: Apache-2.0
/* Prints robstrided's state samples with nothing but the Cyclone DDS C API and
 * the types idlc generates from idl/robstride_msgs.idl: proof that any DDS
 * binding can use the interface.
 *
 *   print_state [--domain N] [COUNT [TOPIC_PREFIX]]     default: domain $ROBSTRIDE_DOMAIN or 0, 10 samples,
 *                                                       rt/robstride/
 *
 * With DDS Security, through the standard Cyclone configuration and nothing in this file:
 *   CYCLONEDDS_URI="$CYCLONEDDS_URI,$(robstridectl --keystore DIR security xml observer)" print_state
 *
 * Exits 0 after COUNT samples, 1 when none arrives within 10 s. */
#include <dds/dds.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "robstride_msgs.h"

static const char* lifecycle_name(uint8_t lifecycle) {
  static const char* const names[] = {"disabled", "enabling", "enabled", "switching",
                                      "fault",    "timeout",  "offline", "estop"};
  return lifecycle < sizeof names / sizeof names[0] ? names[lifecycle] : "?";
}

static const char* mode_name(uint8_t mode) {
  static const char* const names[] = {"mit", "position", "velocity", "current", "damp", "hold"};
  return mode < sizeof names / sizeof names[0] ? names[mode] : "?";
}

static const char usage[] =
    "usage: print_state [--domain N] [COUNT [TOPIC_PREFIX]]\n"
    "Prints COUNT of robstrided's state samples (default 10) from TOPIC_PREFIX (default rt/robstride/)\n"
    "on DDS domain N (default: $ROBSTRIDE_DOMAIN, else 0); exits 1 when none arrives within 10 s.\n";

/* A whole number in [min, max], or -1. */
static long parse_count(const char* text, long min, long max) {
  char* end = NULL;
  const long value = strtol(text, &end, 10);
  return (*text != '\0' && *end == '\0' && value >= min && value <= max) ? value : -1;
}

int main(int argc, char** argv) {
  long count = 10;
  long domain = 0;
  const char* from_environment = getenv("ROBSTRIDE_DOMAIN"); /* NOLINT(concurrency-mt-unsafe): no threads yet */
  if (from_environment != NULL) {
    domain = parse_count(from_environment, 0, 232);
    if (domain < 0) {
      (void)fprintf(stderr, "print_state: ROBSTRIDE_DOMAIN=%s: not a DDS domain id (0..232); unset it or fix it\n",
                    from_environment);
      return 2;
    }
  }
  const char* prefix = "rt/robstride/";
  int positional = 0;
  for (int i = 1; i < argc; ++i) {
    if (strcmp(argv[i], "-h") == 0 || strcmp(argv[i], "--help") == 0) {
      (void)fputs(usage, stdout);
      return 0;
    }
    if (strcmp(argv[i], "--domain") == 0 && i + 1 < argc) {
      domain = parse_count(argv[++i], 0, 232);
      if (domain < 0) {
        (void)fprintf(stderr, "print_state: --domain %s: not a DDS domain id (0..232)\n%s", argv[i], usage);
        return 2;
      }
    } else if (positional == 0 && argv[i][0] != '-') {
      count = parse_count(argv[i], 1, 1000000000L);
      if (count < 0) {
        (void)fprintf(stderr, "print_state: COUNT %s: not a positive whole number\n%s", argv[i], usage);
        return 2;
      }
      ++positional;
    } else if (positional == 1 && argv[i][0] != '-') {
      prefix = argv[i];
      ++positional;
    } else {
      (void)fprintf(stderr, "print_state: unexpected argument '%s'\n%s", argv[i], usage);
      return 2;
    }
  }
  char topic_name[256];
  if (snprintf(topic_name, sizeof topic_name, "%sstate", prefix) >= (int)sizeof topic_name) {
    (void)fprintf(stderr, "print_state: topic prefix '%s' is too long\n", prefix);
    return 2;
  }

  const dds_entity_t participant = dds_create_participant((dds_domainid_t)domain, NULL, NULL);
  if (participant < 0) {
    (void)fprintf(stderr, "print_state: dds_create_participant: %s\n", dds_strretcode(participant));
    return 1;
  }
  const dds_entity_t topic =
      dds_create_topic(participant, &robstride_msgs_msg_dds__BusState__desc, topic_name, NULL, NULL);
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 1);
  const dds_entity_t reader = dds_create_reader(participant, topic, qos, NULL);
  dds_delete_qos(qos);
  const dds_entity_t waitset = dds_create_waitset(participant);
  const dds_entity_t readable = dds_create_readcondition(reader, DDS_ANY_STATE);
  dds_waitset_attach(waitset, readable, 0);

  long printed = 0;
  while (printed < count) {
    if (dds_waitset_wait(waitset, NULL, 0, DDS_SECS(10)) <= 0) {
      (void)fprintf(stderr,
                    "print_state: no state sample on %s within 10 s; is robstrided running (same domain, same "
                    "CYCLONEDDS_URI)?\n",
                    topic_name);
      dds_delete(participant);
      return 1;
    }
    void* samples[1] = {NULL};
    dds_sample_info_t info;
    while (printed < count && dds_take(reader, samples, &info, 1, 1) > 0) {
      const robstride_msgs_msg_dds__BusState_* state = samples[0];
      if (info.valid_data) {
        for (uint32_t i = 0; i < state->motors._length; ++i) {
          const robstride_msgs_msg_dds__MotorState_* m = &state->motors._buffer[i];
          printf("%s #%llu %s id %u %s %s pos %.3f vel %.3f torque %.3f temp %.1f age %lld us\n", state->bus,
                 (unsigned long long)state->sequence_number, m->name, m->id, lifecycle_name(m->lifecycle),
                 mode_name(m->mode), m->position, m->velocity, m->torque, m->temperature,
                 (long long)(m->feedback_age_ns / 1000));
        }
        ++printed;
      }
      dds_return_loan(reader, samples, 1);
    }
  }
  (void)fflush(stdout);
  dds_delete(participant);
  return 0;
}
