/* A third-party client of dockplan's DDS interface: Eclipse Cyclone DDS's C API and types that
 * Cyclone's idlc generated from the DDS-level IDL the build ships (build/idl/dds). It knows nothing
 * of Fast DDS or of the project's C++ code, and does only what README "Plans over DDS" tells a
 * third-party client to do: register the types under the names idlc gives them, use the QoS of
 * the topic table, wait until both service endpoints are matched, send once, correlate the reply
 * by the id in the payload. cyclone_interop_test runs it; every mode prints JSON lines on stdout.
 *
 *   cyclone_client first-replies <domain> <clients> <timeout_ms> <heading_rad> <pitch_rad> <u> <v>
 *       <clients> fresh clients, one after another, each its own participant (and so, being the
 *       domain's only one, its own DDSI instance: nothing it learnt survives it). Each sends one
 *       request as soon as both endpoints are matched and waits <timeout_ms> for its reply.
 *   cyclone_client bad-requests <domain> <timeout_ms>
 *       malformed requests (NaN heading, pitch out of range, offset of 3 values, unknown nominal
 *       path), each answered with BAD_REQUEST and a message.
 *   cyclone_client round-trips <domain> <requests> <warmup> <heading_rad> <pitch_rad>
 *       one client, requests back to back; round-trip percentiles.
 *   cyclone_client joint-states <domain> <samples> <timeout_ms>
 *       a reader of rt/dockplan/joint_states (sensor_msgs/msg/JointState's layout, best effort,
 *       keep last 1): names and positions of the first samples.
 *   cyclone_client docking-status <domain> <timeout_ms>
 *       a late-joining reader of rt/dockplan/docking_status (reliable, transient local, keep
 *       last 1): the current status.
 * The exit status is 0 when the mode ran (what it found is in the output), 2 on a setup error. */
#include <inttypes.h>
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "dds/dds.h"
#include "dockplan/msg/DockingStatus.h"
#include "dockplan/msg/JointSetpoint.h"
#include "dockplan/msg/PlanReply.h"
#include "dockplan/msg/PlanRequest.h"
#include "sensor_msgs/msg/JointState.h"

#define DEG (M_PI / 180.0)

static int64_t now_ns(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (int64_t)ts.tv_sec * 1000000000 + ts.tv_nsec;
}

static void fail(const char* what, dds_return_t rc) {
  fprintf(stderr, "cyclone_client: %s: %s\n", what, dds_strretcode(rc));
  exit(2);
}

static dds_entity_t check(const char* what, dds_entity_t e) {
  if (e < 0) fail(what, e);
  return e;
}

/* The service QoS of docs/design.md's topic table: reliable, volatile, keep last 10. */
static dds_qos_t* service_qos(void) {
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 10);
  return qos;
}

typedef struct {
  dds_entity_t participant, request_writer, reply_reader, waitset, readable;
  uint64_t client_id, sequence;
} client_t;

static uint64_t random_id(void) {
  uint64_t id = 0;
  FILE* f = fopen("/dev/urandom", "rb");
  while (f != NULL && id == 0) {
    if (fread(&id, sizeof id, 1, f) != 1) break;
  }
  if (f != NULL) fclose(f);
  return id != 0 ? id : (uint64_t)now_ns() | 1u;
}

static void client_open(client_t* c, dds_domainid_t domain) {
  c->participant = check("participant", dds_create_participant(domain, NULL, NULL));
  dds_qos_t* qos = service_qos();
  const dds_entity_t rq = check("request topic",
                                dds_create_topic(c->participant, &dockplan_msg_dds__PlanRequest__desc,
                                                 "rq/dockplan/planRequest", NULL, NULL));
  const dds_entity_t rr = check("reply topic",
                                dds_create_topic(c->participant, &dockplan_msg_dds__PlanReply__desc,
                                                 "rr/dockplan/planReply", NULL, NULL));
  c->request_writer = check("request writer", dds_create_writer(c->participant, rq, qos, NULL));
  c->reply_reader = check("reply reader", dds_create_reader(c->participant, rr, qos, NULL));
  dds_delete_qos(qos);
  c->waitset = check("waitset", dds_create_waitset(c->participant));
  c->readable = check("read condition", dds_create_readcondition(c->reply_reader, DDS_ANY_STATE));
  dds_return_t rc = dds_waitset_attach(c->waitset, c->readable, 0);
  if (rc != DDS_RETCODE_OK) fail("attach", rc);
  c->client_id = random_id();
  c->sequence = 0;
}

/* The request/reply contract: both endpoints matched before the first request. */
static bool client_wait_for_service(const client_t* c, int64_t deadline) {
  while (now_ns() < deadline) {
    dds_publication_matched_status_t pub;
    dds_subscription_matched_status_t sub;
    if (dds_get_publication_matched_status(c->request_writer, &pub) == DDS_RETCODE_OK &&
        dds_get_subscription_matched_status(c->reply_reader, &sub) == DDS_RETCODE_OK &&
        pub.current_count > 0 && sub.current_count > 0) {
      return true;
    }
    dds_sleepfor(DDS_USECS(200));
  }
  return false;
}

/* Sends request (its id set here) once and waits for the reply with the same id until deadline;
 * replies to other clients (same topic) and stale ones are skipped. */
static bool client_call(client_t* c, dockplan_msg_dds__PlanRequest_* request,
                        dockplan_msg_dds__PlanReply_* reply, int64_t deadline) {
  request->id.client_id = c->client_id;
  request->id.sequence_number = ++c->sequence;
  const dds_return_t rc = dds_write(c->request_writer, request);
  if (rc != DDS_RETCODE_OK) fail("write", rc);
  for (;;) {
    void* samples[1] = {reply};
    dds_sample_info_t info;
    while (dds_take(c->reply_reader, samples, &info, 1, 1) == 1) {
      if (info.valid_data && reply->id.client_id == c->client_id &&
          reply->id.sequence_number == c->sequence) {
        return true;
      }
    }
    const int64_t left = deadline - now_ns();
    if (left <= 0) return false;
    dds_waitset_wait(c->waitset, NULL, 0, left);
  }
}

static void client_close(client_t* c) { dds_delete(c->participant); }

static void print_string(const char* s) {
  putchar('"');
  for (; s != NULL && *s != '\0'; ++s) {
    if (*s == '"' || *s == '\\') printf("\\%c", *s);
    else if ((unsigned char)*s < 0x20) printf("\\u%04x", *s);
    else putchar(*s);
  }
  putchar('"');
}

static void print_path(const dockplan_msg_dds__ApproachPathChoice_* p) {
  if (!p->valid) {
    printf("null");
    return;
  }
  printf("{\"u_m\":%.17g,\"v_m\":%.17g,\"radius_m\":%.17g,\"guaranteed_offset_m\":%.17g,\"in_region\":%s}",
         p->u_m, p->v_m, p->radius_m, p->guaranteed_offset_m, p->centre_in_region ? "true" : "false");
}

static const char* status_name(uint8_t status) {
  switch (status) {
    case dockplan_msg_dds__PlanReply_Constants_OK: return "ok";
    case dockplan_msg_dds__PlanReply_Constants_BAD_REQUEST: return "bad request";
    case dockplan_msg_dds__PlanReply_Constants_OUTSIDE_STUDY: return "outside study";
    case dockplan_msg_dds__PlanReply_Constants_NO_GUARANTEED_REGION: return "no guaranteed region";
    case dockplan_msg_dds__PlanReply_Constants_INTERNAL_ERROR: return "internal error";
    default: return "unknown";
  }
}

/* The reply in the shape of `dockplan plan --json`, so the test compares the two directly. */
static void print_reply(const dockplan_msg_dds__PlanReply_* r) {
  printf("{\"status\":");
  print_string(status_name(r->status));
  printf(",\"message\":");
  print_string(r->message);
  printf(",\"heading_deg\":%.17g,\"pitch_deg\":%.17g,\"direction_error_deg\":%.17g,\"solved_on_demand\":%s",
         r->heading_rad / DEG, r->pitch_rad / DEG, r->direction_error_rad / DEG,
         r->solved_on_demand ? "true" : "false");
  printf(",\"optimal\":{\"mec\":");
  print_path(&r->optimal_mec);
  printf(",\"inscribed\":");
  print_path(&r->optimal_inscribed);
  printf("},\"v_th_mps\":%.17g,\"joint_names\":[", r->v_th_mps);
  for (uint32_t i = 0; i < r->joint_names._length; ++i) {
    if (i > 0) putchar(',');
    print_string(r->joint_names._buffer[i]);
  }
  printf("],\"model\":{\"name\":");
  print_string(r->model_name);
  printf(",\"sha256\":");
  print_string(r->model_sha256);
  printf("},\"study\":");
  print_string(r->study_name);
  printf(",\"nominal_pose\":");
  if (r->has_docking_pose) {
    printf("{\"u_m\":%.17g,\"v_m\":%.17g,\"q\":[", r->nominal_u_m, r->nominal_v_m);
    for (uint32_t i = 0; i < r->q._length; ++i) printf("%s%.17g", i > 0 ? "," : "", r->q._buffer[i]);
    const geometry_msgs_msg_dds__Pose_* p = &r->tcp_pose;
    printf("],\"s_m\":%.17g,\"tcp_position_m\":[%.17g,%.17g,%.17g],\"tcp_quaternion_xyzw\":[%.17g,%.17g,%.17g,%.17g]}",
           r->s_m, p->position.x, p->position.y, p->position.z, p->orientation.x, p->orientation.y,
           p->orientation.z, p->orientation.w);
  } else {
    printf("null");
  }
  printf(",\"at_offset\":");
  if (r->offset_given) {
    printf("{\"grid_u_m\":%.17g,\"grid_v_m\":%.17g,\"on_grid\":%s,\"metric_mps\":%.17g,\"in_guaranteed_region\":%s}",
           r->offset_path_u_m, r->offset_path_v_m, r->offset_on_grid ? "true" : "false", r->metric_mps,
           r->in_guaranteed_region ? "true" : "false");
  } else {
    printf("null");
  }
  printf("}");
}

static void set_request(dockplan_msg_dds__PlanRequest_* request, double heading, double pitch,
                        double* offset, uint32_t offset_size, uint8_t nominal) {
  memset(request, 0, sizeof *request);
  request->heading_rad = heading;
  request->pitch_rad = pitch;
  request->offset_m._buffer = offset;
  request->offset_m._length = offset_size;
  request->offset_m._maximum = offset_size;
  request->offset_m._release = false;
  request->nominal_path = nominal;
}

static int first_replies(dds_domainid_t domain, int clients, int timeout_ms, double heading,
                         double pitch, double u, double v) {
  double offset[2] = {u, v};
  for (int k = 0; k < clients; ++k) {
    client_t c;
    const int64_t start = now_ns();
    client_open(&c, domain);
    const bool matched = client_wait_for_service(&c, start + DDS_SECS(30));
    const int64_t matched_at = now_ns();
    bool got = false;
    dockplan_msg_dds__PlanReply_ reply;
    memset(&reply, 0, sizeof reply);
    if (matched) {
      dockplan_msg_dds__PlanRequest_ request;
      set_request(&request, heading, pitch, offset, 2, dockplan_msg_dds__PlanRequest_Constants_NOMINAL_INSCRIBED);
      got = client_call(&c, &request, &reply, matched_at + DDS_MSECS(timeout_ms));
    }
    const int64_t done = now_ns();
    printf("{\"client\":%d,\"matched\":%s,\"first_reply\":%s,\"match_ms\":%.3f,\"reply_ms\":%.3f", k,
           matched ? "true" : "false", got ? "true" : "false", (double)(matched_at - start) / 1e6,
           (double)(done - matched_at) / 1e6);
    if (got) {
      printf(",\"reply\":");
      print_reply(&reply);
    }
    printf("}\n");
    fflush(stdout);
    dds_sample_free(&reply, &dockplan_msg_dds__PlanReply__desc, DDS_FREE_CONTENTS);
    client_close(&c);
  }
  return 0;
}

static int bad_requests(dds_domainid_t domain, int timeout_ms) {
  client_t c;
  client_open(&c, domain);
  if (!client_wait_for_service(&c, now_ns() + DDS_SECS(30))) {
    printf("{\"matched\":false}\n");
    return 0;
  }
  struct {
    const char* name;
    double heading, pitch;
    uint32_t offset_size;
    uint8_t nominal;
  } cases[] = {
      {"nan heading", NAN, 0.0, 0, 0},
      {"pitch 95 deg", M_PI, 95.0 * DEG, 0, 0},
      {"offset of 3 values", M_PI, 0.0, 3, 0},
      {"nominal path 7", M_PI, 0.0, 0, 7},
  };
  double offset[3] = {0.1, 0.0, 0.0};
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
    dockplan_msg_dds__PlanRequest_ request;
    set_request(&request, cases[i].heading, cases[i].pitch, offset, cases[i].offset_size, cases[i].nominal);
    dockplan_msg_dds__PlanReply_ reply;
    memset(&reply, 0, sizeof reply);
    const bool got = client_call(&c, &request, &reply, now_ns() + DDS_MSECS(timeout_ms));
    printf("{\"case\":");
    print_string(cases[i].name);
    printf(",\"reply\":%s,\"status\":%d,\"message\":", got ? "true" : "false", got ? reply.status : -1);
    print_string(got ? reply.message : "");
    printf("}\n");
    dds_sample_free(&reply, &dockplan_msg_dds__PlanReply__desc, DDS_FREE_CONTENTS);
  }
  client_close(&c);
  return 0;
}

static int compare_i64(const void* a, const void* b) {
  const int64_t x = *(const int64_t*)a, y = *(const int64_t*)b;
  return (x > y) - (x < y);
}

static int round_trips(dds_domainid_t domain, int requests, int warmup, double heading, double pitch) {
  client_t c;
  client_open(&c, domain);
  if (!client_wait_for_service(&c, now_ns() + DDS_SECS(30))) {
    printf("{\"matched\":false}\n");
    return 0;
  }
  int64_t* rtt = calloc((size_t)requests, sizeof *rtt);
  int failed = 0, n = 0;
  dockplan_msg_dds__PlanReply_ reply;
  memset(&reply, 0, sizeof reply);
  for (int r = 0; r < warmup + requests; ++r) {
    dockplan_msg_dds__PlanRequest_ request;
    set_request(&request, heading, pitch, NULL, 0, 0);
    const int64_t t0 = now_ns();
    const bool got = client_call(&c, &request, &reply, t0 + DDS_SECS(5));
    const int64_t t1 = now_ns();
    if (!got) ++failed;
    else if (r >= warmup) rtt[n++] = t1 - t0;
  }
  qsort(rtt, (size_t)n, sizeof *rtt, compare_i64);
  const double p50 = n > 0 ? (double)rtt[n / 2] / 1e3 : 0.0;
  const double p99 = n > 0 ? (double)rtt[(n * 99) / 100 < n ? (n * 99) / 100 : n - 1] / 1e3 : 0.0;
  printf("{\"requests\":%d,\"failed_requests\":%d,\"p50_us\":%.1f,\"p99_us\":%.1f}\n", n, failed, p50, p99);
  dds_sample_free(&reply, &dockplan_msg_dds__PlanReply__desc, DDS_FREE_CONTENTS);
  free(rtt);
  client_close(&c);
  return 0;
}

static int docking_status(dds_domainid_t domain, int timeout_ms) {
  const dds_entity_t participant = check("participant", dds_create_participant(domain, NULL, NULL));
  const dds_entity_t topic = check("status topic",
                                   dds_create_topic(participant, &dockplan_msg_dds__DockingStatus__desc,
                                                    "rt/dockplan/docking_status", NULL, NULL));
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_durability(qos, DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 1);
  const dds_entity_t reader = check("status reader", dds_create_reader(participant, topic, qos, NULL));
  dds_delete_qos(qos);
  const dds_entity_t waitset = check("waitset", dds_create_waitset(participant));
  const dds_entity_t readable = check("read condition", dds_create_readcondition(reader, DDS_ANY_STATE));
  dds_waitset_attach(waitset, readable, 0);
  dockplan_msg_dds__DockingStatus_ status;
  memset(&status, 0, sizeof status);
  void* samples[1] = {&status};
  dds_sample_info_t info;
  bool got = false;
  const int64_t deadline = now_ns() + DDS_MSECS(timeout_ms);
  while (!got && now_ns() < deadline) {
    dds_waitset_wait(waitset, NULL, 0, deadline - now_ns());
    while (dds_take(reader, samples, &info, 1, 1) == 1) got = got || info.valid_data;
  }
  printf("{\"status\":%s", got ? "true" : "false");
  if (got) {
    printf(",\"phase\":%d,\"seq\":%" PRIu64 ",\"reason\":", status.phase, status.seq);
    print_string(status.reason);
    printf(",\"model_sha256\":");
    print_string(status.model_sha256);
  }
  printf("}\n");
  dds_sample_free(&status, &dockplan_msg_dds__DockingStatus__desc, DDS_FREE_CONTENTS);
  dds_delete(participant);
  return 0;
}

/* A best-effort, keep-last-1 reader of one topic (as the project's stream and state topics are
 * written) with a waitset that wakes when a sample arrives. */
static dds_entity_t stream_reader(dds_entity_t participant, const dds_topic_descriptor_t* type,
                                  const char* topic_name, dds_entity_t* waitset) {
  const dds_entity_t topic = check("topic", dds_create_topic(participant, type, topic_name, NULL, NULL));
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_BEST_EFFORT, 0);
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 1);
  const dds_entity_t reader = check("reader", dds_create_reader(participant, topic, qos, NULL));
  dds_delete_qos(qos);
  *waitset = check("waitset", dds_create_waitset(participant));
  dds_waitset_attach(*waitset, check("read condition", dds_create_readcondition(reader, DDS_ANY_STATE)), 0);
  return reader;
}

static int joint_states(dds_domainid_t domain, int wanted, int timeout_ms) {
  const dds_entity_t participant = check("participant", dds_create_participant(domain, NULL, NULL));
  dds_entity_t waitset = 0;
  const dds_entity_t reader =
      stream_reader(participant, &sensor_msgs_msg_dds__JointState__desc, "rt/dockplan/joint_states", &waitset);
  sensor_msgs_msg_dds__JointState_ state;
  memset(&state, 0, sizeof state);
  void* samples[1] = {&state};
  dds_sample_info_t info;
  int got = 0;
  const int64_t deadline = now_ns() + DDS_MSECS(timeout_ms);
  while (got < wanted && now_ns() < deadline) {
    dds_waitset_wait(waitset, NULL, 0, deadline - now_ns());
    while (got < wanted && dds_take(reader, samples, &info, 1, 1) == 1) {
      if (!info.valid_data) continue;
      ++got;
      printf("{\"sec\":%d,\"nanosec\":%u,\"name\":[", state.header.stamp.sec, state.header.stamp.nanosec);
      for (uint32_t i = 0; i < state.name._length; ++i) {
        if (i > 0) putchar(',');
        print_string(state.name._buffer[i]);
      }
      printf("],\"position\":[");
      for (uint32_t i = 0; i < state.position._length; ++i) printf("%s%.17g", i > 0 ? "," : "", state.position._buffer[i]);
      printf("],\"velocity_size\":%u}\n", state.velocity._length);
    }
  }
  dds_sample_free(&state, &sensor_msgs_msg_dds__JointState__desc, DDS_FREE_CONTENTS);
  dds_delete(participant);
  return 0;
}

/* joint-setpoint DOMAIN N TIMEOUT_MS: a reader of rt/dockplan/joint_setpoint (best effort, keep
 * last 1, as the planner writes it) prints N setpoints: seq, names, positions. */
static int joint_setpoints(dds_domainid_t domain, int wanted, int timeout_ms) {
  const dds_entity_t participant = check("participant", dds_create_participant(domain, NULL, NULL));
  dds_entity_t waitset = 0;
  const dds_entity_t reader = stream_reader(participant, &dockplan_msg_dds__JointSetpoint__desc,
                                            "rt/dockplan/joint_setpoint", &waitset);
  dockplan_msg_dds__JointSetpoint_ setpoint;
  memset(&setpoint, 0, sizeof setpoint);
  void* samples[1] = {&setpoint};
  dds_sample_info_t info;
  int got = 0;
  const int64_t deadline = now_ns() + DDS_MSECS(timeout_ms);
  while (got < wanted && now_ns() < deadline) {
    dds_waitset_wait(waitset, NULL, 0, deadline - now_ns());
    while (got < wanted && dds_take(reader, samples, &info, 1, 1) == 1) {
      if (!info.valid_data) continue;
      ++got;
      printf("{\"seq\":%" PRIu64 ",\"names\":[", setpoint.seq);
      for (uint32_t i = 0; i < setpoint.names._length; ++i) {
        if (i > 0) putchar(',');
        print_string(setpoint.names._buffer[i]);
      }
      printf("],\"position\":[");
      for (uint32_t i = 0; i < setpoint.position._length; ++i) printf("%s%.17g", i > 0 ? "," : "", setpoint.position._buffer[i]);
      printf("],\"velocity_size\":%u,\"acceleration_size\":%u}\n", setpoint.velocity._length,
             setpoint.acceleration._length);
    }
  }
  dds_sample_free(&setpoint, &dockplan_msg_dds__JointSetpoint__desc, DDS_FREE_CONTENTS);
  dds_delete(participant);
  return 0;
}

int main(int argc, char** argv) {
  if (argc >= 9 && strcmp(argv[1], "first-replies") == 0) {
    return first_replies(atoi(argv[2]), atoi(argv[3]), atoi(argv[4]), atof(argv[5]), atof(argv[6]),
                         atof(argv[7]), atof(argv[8]));
  }
  if (argc >= 4 && strcmp(argv[1], "bad-requests") == 0) return bad_requests(atoi(argv[2]), atoi(argv[3]));
  if (argc >= 7 && strcmp(argv[1], "round-trips") == 0) {
    return round_trips(atoi(argv[2]), atoi(argv[3]), atoi(argv[4]), atof(argv[5]), atof(argv[6]));
  }
  if (argc >= 5 && strcmp(argv[1], "joint-setpoint") == 0) {
    return joint_setpoints(atoi(argv[2]), atoi(argv[3]), atoi(argv[4]));
  }
  if (argc >= 5 && strcmp(argv[1], "joint-states") == 0) {
    return joint_states(atoi(argv[2]), atoi(argv[3]), atoi(argv[4]));
  }
  if (argc >= 4 && strcmp(argv[1], "docking-status") == 0) return docking_status(atoi(argv[2]), atoi(argv[3]));
  fprintf(stderr, "usage: see the comment at the top of cyclone_client.c\n");
  return 2;
}
