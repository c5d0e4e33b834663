// SPDX-License-Identifier: Apache-2.0
/* Prints robstrided's state samples with nothing but the Cyclone DDS C API and
 * the types idlc generates from idl/robstride_msgs.idl: proof that any DDS
 * binding can use the interface.
 *
 *   print_state [COUNT [TOPIC_PREFIX]]     default: 10 samples, rt/robstride/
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

int main(int argc, char** argv) {
  const long count = argc > 1 ? strtol(argv[1], NULL, 10) : 10;
  const char* prefix = argc > 2 ? argv[2] : "rt/robstride/";
  char topic_name[256];
  if (snprintf(topic_name, sizeof topic_name, "%sstate", prefix) >= (int)sizeof topic_name) {
    (void)fprintf(stderr, "print_state: topic prefix '%s' is too long\n", prefix);
    return 2;
  }

  const dds_entity_t participant = dds_create_participant(DDS_DOMAIN_DEFAULT, NULL, NULL);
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
