/* SPDX-License-Identifier: Apache-2.0 */
/* Sends robstrided requests it must refuse before they cost it memory: with unbounded strings
 * (unbounded_request.idl), `huge` requests whose client_id and motor are MiB long each, then
 * `small` requests whose client_id is one byte over its bound.
 *   oversize_sender TOPIC HUGE_MIB HUGE_COUNT SMALL_COUNT */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dds/dds.h"
#include "unbounded_request.h"

/* A failed diagnostic print cannot be reported anywhere better; the exit code still says it. */
static void complain(const char* what, const char* detail) {
  (void)fprintf(stderr, "oversize_sender: %s%s\n", what, detail);
}

static char* filled(size_t length) {
  char* text = malloc(length + 1);
  if (text == NULL) {
    return NULL;
  }
  memset(text, 'x', length);
  text[length] = '\0';
  return text;
}

int main(int argc, char** argv) {
  if (argc != 5) {
    complain("usage: oversize_sender TOPIC HUGE_MIB HUGE_COUNT SMALL_COUNT", "");
    return 2;
  }
  const size_t huge_bytes = (size_t)strtoul(argv[2], NULL, 10) << 20U;
  const int huge_count = atoi(argv[3]);
  const int small_count = atoi(argv[4]);
  const dds_entity_t participant = dds_create_participant(DDS_DOMAIN_DEFAULT, NULL, NULL);
  const dds_entity_t topic = dds_create_topic(participant, &robstride_msgs_msg_dds__Request__desc, argv[1], NULL, NULL);
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(10));
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 32);
  const dds_entity_t writer = dds_create_writer(participant, topic, qos, NULL);
  dds_delete_qos(qos);
  if (participant < 0 || topic < 0 || writer < 0) {
    complain("could not create the DDS entities", "");
    return 1;
  }
  uint32_t status = 0;
  for (int i = 0; i < 1000 && !(status & DDS_PUBLICATION_MATCHED_STATUS); ++i) {
    dds_get_status_changes(writer, &status);
    dds_sleepfor(DDS_MSECS(10));
  }
  if (!(status & DDS_PUBLICATION_MATCHED_STATUS)) {
    complain("no reader on ", argv[1]);
    return 1;
  }
  char empty[] = "";
  robstride_msgs_msg_dds__Request_ r;
  memset(&r, 0, sizeof r);
  r.bus = empty;
  r.param_name = empty;
  r.op = 5; /* disable: harmless had it been taken */
  for (int i = 0; i < huge_count; ++i) {
    r.client_id = filled(huge_bytes);
    r.motor = filled(huge_bytes);
    if (r.client_id == NULL || r.motor == NULL) {
      complain("out of memory", "");
      return 1;
    }
    r.request_id = (uint64_t)i + 1;
    if (dds_write(writer, &r) < 0) {
      complain("a huge write failed", "");
    }
    free(r.client_id);
    free(r.motor);
  }
  char over[129];
  memset(over, 'y', 128);
  over[128] = '\0'; /* string<127>: one byte too long */
  char motor[] = "shoulder";
  r.client_id = over;
  r.motor = motor;
  for (int i = 0; i < small_count; ++i) {
    r.request_id = 1000U + (uint64_t)i;
    if (dds_write(writer, &r) < 0) {
      complain("a small write failed", "");
    }
  }
  /* A reader that dropped an oversize sample need not acknowledge it: waiting is all this is for. */
  (void)dds_wait_for_acks(writer, DDS_SECS(30));
  (void)dds_delete(participant);
  (void)printf("sent %d huge and %d small requests\n", huge_count, small_count);
  return 0;
}
