/* A client written against Cyclone DDS (C, types from `idlc -l c` on the idl/ files) that talks to
 * the Fast DDS services: it publishes an obstacle and three task commands (one valid, one of an
 * unknown type, one with a NaN gain, which only a DDS app can send: the CLI's JSON has no NaN),
 * then reads rt/clearance/controller_status until it has the replies of all three.
 *
 *   clearance_cyclone_client DOMAIN [LINGER_S]
 *
 * Prints one line per reply ("REPLY <what> <request_id> accepted|refused: <reason>"), then
 * "DONE <exit code>", then keeps the obstacle's writer for LINGER_S seconds (default 0) or until
 * SIGTERM, so that the caller can see the obstacle in proximity's frames while its writer lives.
 * Exit 0: the valid command accepted, both malformed ones refused with a non-empty reason (the
 * NaN one's naming a finite number). 1: a wrong reply; 2: setup or timeout.
 *
 * The Fast DDS side serialises plain CDR (XCDR1), the types are @final: every reader and writer
 * here asks for XCDR1. The network (loopback, unicast peers) comes from CYCLONEDDS_URI. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "dds/dds.h"
#include "obstacle.h"
#include "status.h"
#include "task.h"

static volatile sig_atomic_t g_stop = 0;
static void onSignal(int sig) {
  (void)sig;
  g_stop = 1;
}

static double now_s(void) { return 1e-9 * (double)dds_time(); }

static void copy(char* dst, size_t size, const char* src) {
  strncpy(dst, src, size - 1);
  dst[size - 1] = '\0';
}

static int fail(const char* what, dds_return_t rc) {
  fprintf(stderr, "cyclone_client: %s: %s\n", what, dds_strretcode(rc));
  return 2;
}

/* Waits until `entity` (a writer or a reader) has a match, up to `timeout_s`. */
static int waitMatched(dds_entity_t entity, int is_writer, double timeout_s) {
  const double deadline = now_s() + timeout_s;
  while (now_s() < deadline && !g_stop) {
    uint32_t count = 0;
    if (is_writer) {
      dds_publication_matched_status_t st;
      if (dds_get_publication_matched_status(entity, &st) == DDS_RETCODE_OK) count = st.current_count;
    } else {
      dds_subscription_matched_status_t st;
      if (dds_get_subscription_matched_status(entity, &st) == DDS_RETCODE_OK)
        count = st.current_count;
    }
    if (count > 0) return 1;
    dds_sleepfor(DDS_MSECS(20));
  }
  return 0;
}

struct Expect {
  const char* what;
  char request_id[65];
  int seen;
  int accepted;
  char reason[257];
};

int main(int argc, char** argv) {
  if (argc < 2) {
    fprintf(stderr, "usage: %s DOMAIN [LINGER_S]\n", argv[0]);
    return 2;
  }
  const dds_domainid_t domain = (dds_domainid_t)atoi(argv[1]);
  const double linger_s = argc > 2 ? atof(argv[2]) : 0.0;
  signal(SIGTERM, onSignal);
  signal(SIGINT, onSignal);
  setvbuf(stdout, NULL, _IOLBF, 0);

  const dds_entity_t participant = dds_create_participant(domain, NULL, NULL);
  if (participant < 0) return fail("create participant", participant);

  const dds_data_representation_id_t xcdr1[] = {DDS_DATA_REPRESENTATION_XCDR1};

  /* rt/clearance/obstacles: reliable, transient-local, keep-last 1. Deleting the writer must not
   * dispose the obstacle (it stays in the world, as with `clearance pub obstacle add`). */
  dds_qos_t* oqos = dds_create_qos();
  dds_qset_reliability(oqos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_durability(oqos, DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_qset_history(oqos, DDS_HISTORY_KEEP_LAST, 1);
  dds_qset_writer_data_lifecycle(oqos, false);
  dds_qset_data_representation(oqos, 1, xcdr1);
  const dds_entity_t otopic =
      dds_create_topic(participant, &clearance_msg_Obstacle_desc, "rt/clearance/obstacles", NULL, NULL);
  if (otopic < 0) return fail("create topic obstacles", otopic);
  const dds_entity_t owriter = dds_create_writer(participant, otopic, oqos, NULL);
  dds_delete_qos(oqos);
  if (owriter < 0) return fail("create obstacle writer", owriter);

  /* rt/clearance/task_command: reliable, volatile, keep-last 32. */
  dds_qos_t* tqos = dds_create_qos();
  dds_qset_reliability(tqos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_durability(tqos, DDS_DURABILITY_VOLATILE);
  dds_qset_history(tqos, DDS_HISTORY_KEEP_LAST, 32);
  dds_qset_data_representation(tqos, 1, xcdr1);
  const dds_entity_t ttopic = dds_create_topic(participant, &clearance_msg_TaskCommand_desc,
                                               "rt/clearance/task_command", NULL, NULL);
  if (ttopic < 0) return fail("create topic task_command", ttopic);
  const dds_entity_t twriter = dds_create_writer(participant, ttopic, tqos, NULL);
  dds_delete_qos(tqos);
  if (twriter < 0) return fail("create task writer", twriter);

  /* rt/clearance/controller_status: reliable, volatile, keep-last 8. */
  dds_qos_t* sqos = dds_create_qos();
  dds_qset_reliability(sqos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_durability(sqos, DDS_DURABILITY_VOLATILE);
  dds_qset_history(sqos, DDS_HISTORY_KEEP_LAST, 8);
  dds_qset_data_representation(sqos, 1, xcdr1);
  const dds_entity_t stopic = dds_create_topic(participant, &clearance_msg_ControllerStatus_desc,
                                               "rt/clearance/controller_status", NULL, NULL);
  if (stopic < 0) return fail("create topic controller_status", stopic);
  const dds_entity_t sreader = dds_create_reader(participant, stopic, sqos, NULL);
  dds_delete_qos(sqos);
  if (sreader < 0) return fail("create status reader", sreader);

  /* Discovery: the controller's task reader and status writer, proximity's obstacle reader. */
  if (!waitMatched(twriter, 1, 10.0) || !waitMatched(sreader, 0, 10.0) ||
      !waitMatched(owriter, 1, 10.0)) {
    fprintf(stderr, "cyclone_client: no match with the Fast DDS services within 10 s\n");
    dds_delete(participant);
    return 2;
  }
  printf("MATCHED\n");

  /* The obstacle: a 5 cm sphere 2 m in front of the robot, in the world frame. */
  clearance_msg_Obstacle obstacle;
  memset(&obstacle, 0, sizeof obstacle);
  copy(obstacle.name, sizeof obstacle.name, "cyclone_sphere");
  obstacle.shape = clearance_msg_SHAPE_SPHERE;
  obstacle.radius = 0.05;
  copy(obstacle.frame, sizeof obstacle.frame, "world");
  obstacle.pose[0] = 2.0;
  obstacle.pose[2] = 1.0;
  obstacle.pose[6] = 1.0;
  dds_return_t rc = dds_write(owriter, &obstacle);
  if (rc != DDS_RETCODE_OK) return fail("write obstacle", rc);
  printf("PUBLISHED obstacle cyclone_sphere\n");

  struct Expect expect[3] = {{"valid", "", 0, 0, ""}, {"malformed", "", 0, 0, ""},
                             {"nan_gain", "", 0, 0, ""}};
  const long tag = (long)getpid();
  for (int i = 0; i < 3; ++i)
    snprintf(expect[i].request_id, sizeof expect[i].request_id, "cyclone-%ld-%s", tag,
             expect[i].what);

  clearance_msg_TaskCommand cmd;
  /* Valid: push a posture task towards the reference posture. */
  memset(&cmd, 0, sizeof cmd);
  copy(cmd.request_id, sizeof cmd.request_id, expect[0].request_id);
  cmd.op = clearance_msg_TASK_PUSH;
  copy(cmd.spec.name, sizeof cmd.spec.name, "cyclone_posture");
  copy(cmd.spec.task_type, sizeof cmd.spec.task_type, "posture");
  cmd.spec.level = 3;
  cmd.spec.has_gain = true;
  cmd.spec.gain = 1.0;
  cmd.spec.target.kind = clearance_msg_TARGET_REFERENCE;
  if ((rc = dds_write(twriter, &cmd)) != DDS_RETCODE_OK) return fail("write valid command", rc);
  /* Malformed: a task type that does not exist. */
  memset(&cmd, 0, sizeof cmd);
  copy(cmd.request_id, sizeof cmd.request_id, expect[1].request_id);
  cmd.op = clearance_msg_TASK_PUSH;
  copy(cmd.spec.name, sizeof cmd.spec.name, "cyclone_bad");
  copy(cmd.spec.task_type, sizeof cmd.spec.task_type, "teleport");
  cmd.spec.level = 3;
  if ((rc = dds_write(twriter, &cmd)) != DDS_RETCODE_OK) return fail("write malformed command", rc);
  /* NaN gain: a posture task otherwise valid. */
  memset(&cmd, 0, sizeof cmd);
  copy(cmd.request_id, sizeof cmd.request_id, expect[2].request_id);
  cmd.op = clearance_msg_TASK_PUSH;
  copy(cmd.spec.name, sizeof cmd.spec.name, "cyclone_nan");
  copy(cmd.spec.task_type, sizeof cmd.spec.task_type, "posture");
  cmd.spec.level = 3;
  cmd.spec.has_gain = true;
  cmd.spec.gain = NAN;
  cmd.spec.target.kind = clearance_msg_TARGET_REFERENCE;
  if ((rc = dds_write(twriter, &cmd)) != DDS_RETCODE_OK) return fail("write NaN command", rc);
  printf("PUBLISHED commands %s %s %s\n", expect[0].request_id, expect[1].request_id,
         expect[2].request_id);

  /* The replies: the status carries the last 16, newest last. */
  const double deadline = now_s() + 10.0;
  int seen = 0;
  void* samples[8] = {NULL};
  dds_sample_info_t infos[8];
  while (seen < 3 && now_s() < deadline && !g_stop) {
    const dds_return_t n = dds_take(sreader, samples, infos, 8, 8);
    if (n < 0) return fail("take status", n);
    for (int s = 0; s < n; ++s) {
      if (!infos[s].valid_data) continue;
      const clearance_msg_ControllerStatus* st = (const clearance_msg_ControllerStatus*)samples[s];
      for (uint32_t r = 0; r < st->replies._length; ++r) {
        const clearance_msg_CommandReply* reply = &st->replies._buffer[r];
        for (int i = 0; i < 3; ++i)
          if (!expect[i].seen && strcmp(reply->request_id, expect[i].request_id) == 0) {
            expect[i].seen = 1;
            expect[i].accepted = reply->accepted;
            copy(expect[i].reason, sizeof expect[i].reason, reply->reason);
            ++seen;
            printf("REPLY %s %s %s: %s\n", expect[i].what, reply->request_id,
                   reply->accepted ? "accepted" : "refused", reply->reason);
          }
      }
    }
    if (n > 0) dds_return_loan(sreader, samples, n);
    if (n == 0) dds_sleepfor(DDS_MSECS(10));
  }

  int code = 0;
  for (int i = 0; i < 3; ++i)
    if (!expect[i].seen) {
      printf("MISSING reply to %s (%s)\n", expect[i].what, expect[i].request_id);
      code = 2;
    }
  if (code == 0) {
    if (!expect[0].accepted) {
      printf("WRONG the valid command was refused: %s\n", expect[0].reason);
      code = 1;
    }
    if (expect[1].accepted || expect[1].reason[0] == '\0') {
      printf("WRONG the malformed command was accepted or refused without a reason\n");
      code = 1;
    }
    if (expect[2].accepted || strstr(expect[2].reason, "finite") == NULL) {
      printf("WRONG the NaN gain was accepted or refused without naming a finite number: %s\n",
             expect[2].reason);
      code = 1;
    }
  }
  printf("DONE %d\n", code);

  const double linger_end = now_s() + linger_s;
  while (!g_stop && now_s() < linger_end) dds_sleepfor(DDS_MSECS(20));
  dds_delete(participant);
  return code;
}
