/* ros2_peer: a ROS 2 peer of otaform's --ros2 topics written against Eclipse Cyclone DDS (the
 * other DDS vendor ROS 2 ships with), in C, from otaform's own idl/ros2/ros2_types.idl compiled
 * by Cyclone's idlc (tests/system/CMakeLists.txt). What runtime_ros2_test.cc checks a run
 * against: everything it received and sent, one line each, in LOG.
 *
 *   ros2_peer --domain D --ns NS --agents N --log LOG [--seconds S] [--trace FILE]
 *             [--robot I --period T --x X --y Y --yaw TH [--hostile] [--freeze-after J]
 *              [--free-run]]
 *
 * It always subscribes to rt/NS/agent_<i>/pose and .../reference (i < N) and rt/NS/formation,
 * and logs every participant and endpoint it discovers on the domain (Cyclone's built-in
 * DCPSParticipant, DCPSPublication and DCPSSubscription topics; a participant with its user data,
 * which names otaform's processes). With
 * --robot I it is agent I's robot, a kinematic one in lockstep with the run (docs/ros2.md):
 * once its odometry writer and command reader are matched it publishes nav_msgs/Odometry stamped
 * t_0 = 0 at (X, Y, TH), repeated every 50 ms, and for the j-th geometry_msgs/Twist it takes it
 * integrates the body-frame twist exactly over one period T and publishes the odometry stamped
 * t_{j+1} = (j + 1) T (the run's instants are t_k = k T). --hostile: before each new stamp's
 * odometry it publishes invalid ones of the same stamp (NaN, Inf, wrong frames, a non-unit
 * quaternion, nanosec >= 1e9, a position beyond 1e9), and after it one with another pose.
 * --freeze-after J: after its J-th command it publishes no more odometry (a robot that hangs).
 * --free-run: a robot on its own clock instead (--ros2-odometry-sync latest with a paced run):
 * every 20 ms of wall time it integrates the latest command over 20 ms and publishes the
 * odometry stamped with the time since it started (j * 20 ms), each one logged.
 * Runs until SIGTERM / SIGINT or S seconds (default 120). Traffic stays on 127.0.0.1. --trace:
 * Cyclone's discovery trace into FILE.
 *
 * LOG lines (doubles as %.17g: they read back to the same bits):
 *   self GUID                                 (this peer's participant, 32 hex digits)
 *   participant GUID USER_DATA                (its user data as text, "-" if none)
 *   endpoint writer|reader GUID TOPIC TYPE    (GUID: its participant's)
 *   pose|reference AGENT SEC NANOSEC FRAME X Y Z QX QY QZ QW
 *   formation SEC NANOSEC FRAME COUNT then X Y Z QX QY QZ QW per pose
 *   odom AGENT SEC NANOSEC X Y YAW            (each stamp once, as first sent)
 *   cmd AGENT J LX LY LZ AX AY AZ             (the j-th command, from 0)
 *   hostile AGENT SEC NANOSEC WHAT
 */
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dds/dds.h"
#include "ros2_types.h"

#define MAX_AGENTS 64
#define REPEAT_NS DDS_MSECS(50)

static volatile sig_atomic_t stop_requested = 0;
static void on_signal(int sig) {
  (void)sig;
  stop_requested = 1;
}

static FILE* out;

static void die(const char* what, dds_return_t rc) {
  fprintf(stderr, "ros2_peer: %s: %s\n", what, dds_strretcode(rc));
  exit(1);
}

static dds_entity_t check(dds_entity_t e, const char* what) {
  if (e < 0) die(what, e);
  return e;
}

/* ROS 2's default QoS: reliable, volatile, keep-last 10. */
static dds_qos_t* ros2_qos(void) {
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 10);
  return qos;
}

static dds_entity_t topic(dds_entity_t pp, const dds_topic_descriptor_t* desc, const char* ns,
                          const char* name) {
  char full[512];
  snprintf(full, sizeof full, "rt/%s/%s", ns, name);
  return check(dds_create_topic(pp, desc, full, NULL, NULL), full);
}

static void log_pose(const geometry_msgs_msg_dds__Pose_* p) {
  fprintf(out, " %.17g %.17g %.17g %.17g %.17g %.17g %.17g", p->position.x, p->position.y,
          p->position.z, p->orientation.x, p->orientation.y, p->orientation.z, p->orientation.w);
}

/* Takes everything available from `reader` (loaned samples) and logs it with `log_one`. */
typedef void (*log_fn)(const void* sample, int agent);
static void drain(dds_entity_t reader, log_fn log_one, int agent) {
  void* samples[16];
  dds_sample_info_t infos[16];
  for (;;) {
    memset(samples, 0, sizeof samples);
    const dds_return_t n = dds_take(reader, samples, infos, 16, 16);
    if (n <= 0) return;
    for (dds_return_t i = 0; i < n; i++) {
      if (infos[i].valid_data) log_one(samples[i], agent);
    }
    dds_return_loan(reader, samples, n);
  }
}

static const char* pose_kind;
static void log_pose_stamped(const void* sample, int agent) {
  const geometry_msgs_msg_dds__PoseStamped_* m = sample;
  fprintf(out, "%s %d %d %u %s", pose_kind, agent, m->header.stamp.sec, m->header.stamp.nanosec,
          m->header.frame_id);
  log_pose(&m->pose);
  fputc('\n', out);
}

static void log_formation(const void* sample, int agent) {
  (void)agent;
  const geometry_msgs_msg_dds__PoseArray_* m = sample;
  fprintf(out, "formation %d %u %s %u", m->header.stamp.sec, m->header.stamp.nanosec,
          m->header.frame_id, m->poses._length);
  for (uint32_t i = 0; i < m->poses._length; i++) log_pose(&m->poses._buffer[i]);
  fputc('\n', out);
}

static void log_guid(const dds_guid_t* guid) {
  for (int i = 0; i < 16; i++) fprintf(out, "%02x", guid->v[i]);
}

static void log_participant(const void* sample, int agent) {
  (void)agent;
  const dds_builtintopic_participant_t* p = sample;
  void* data = NULL;
  size_t size = 0;
  fputs("participant ", out);
  log_guid(&p->key);
  fputc(' ', out);
  if (dds_qget_userdata(p->qos, &data, &size) && size > 0) {
    for (size_t i = 0; i < size; i++) {
      const char c = ((const char*)data)[i];
      fputc(c == '\n' || c == '\0' ? ' ' : c, out);
    }
  } else {
    fputc('-', out);
  }
  fputc('\n', out);
  dds_free(data);
}

static void log_endpoint(const void* sample, int is_writer) {
  const dds_builtintopic_endpoint_t* e = sample;
  fprintf(out, "endpoint %s ", is_writer ? "writer" : "reader");
  log_guid(&e->participant_key);
  fprintf(out, " %s %s\n", e->topic_name, e->type_name);
}

/* The kinematic robot of one agent (docs/ros2.md, "Protocol"). */
struct robot {
  int agent;
  double period, x, y, yaw;
  int hostile;
  long long freeze_after; /* no odometry after this many commands; -1: never */
  long long instant;      /* the stamp of the odometry it publishes: t_instant = instant * period */
  long long commands;
  int free_run;
  long long free_ns; /* --free-run: the stamp of the current odometry, ns since the start */
  geometry_msgs_msg_dds__Twist_ twist; /* --free-run: the latest command */
  dds_entity_t odom_writer, cmd_reader;
  char child_frame[64];
};

#define FREE_RUN_STEP_NS 20000000LL

/* The stamp of the robot's current odometry: in lockstep t_instant as otaform computes it
 * (t_k = k T, then ns = llround(t_k * 1e9)); free-running, its own clock. */
static builtin_interfaces_msg_dds__Time_ robot_stamp(const struct robot* r) {
  const long long ns = r->free_run ? r->free_ns : llround((double)r->instant * r->period * 1e9);
  builtin_interfaces_msg_dds__Time_ stamp = {(int32_t)(ns / 1000000000LL),
                                             (uint32_t)(ns % 1000000000LL)};
  return stamp;
}

static void write_odometry(struct robot* r, double x, double y, double qz, double qw,
                           const char* frame, const char* child, uint32_t nanosec_offset) {
  nav_msgs_msg_dds__Odometry_ m;
  memset(&m, 0, sizeof m);
  m.header.stamp = robot_stamp(r);
  m.header.stamp.nanosec += nanosec_offset;
  m.header.frame_id = (char*)frame;
  m.child_frame_id = (char*)child;
  m.pose.pose.position.x = x;
  m.pose.pose.position.y = y;
  m.pose.pose.orientation.z = qz;
  m.pose.pose.orientation.w = qw;
  const dds_return_t rc = dds_write(r->odom_writer, &m);
  if (rc != DDS_RETCODE_OK) die("write odometry", rc);
}

static void publish_hostile(struct robot* r, const char* what, double x, double y, double qz,
                            double qw, const char* frame, const char* child,
                            uint32_t nanosec_offset) {
  const builtin_interfaces_msg_dds__Time_ s = robot_stamp(r);
  fprintf(out, "hostile %d %d %u %s\n", r->agent, s.sec, s.nanosec, what);
  write_odometry(r, x, y, qz, qw, frame, child, nanosec_offset);
}

/* The odometry of the robot's current instant; logged (and, with --hostile, surrounded by
 * invalid samples) the first time only. */
static void publish_odometry(struct robot* r, int first) {
  if (r->freeze_after >= 0 && r->commands > r->freeze_after) return;
  const double qz = sin(r->yaw / 2.0), qw = cos(r->yaw / 2.0);
  if (first && r->hostile) {
    publish_hostile(r, "nan_x", NAN, r->y, qz, qw, "world", r->child_frame, 0);
    publish_hostile(r, "inf_y", r->x, INFINITY, qz, qw, "world", r->child_frame, 0);
    publish_hostile(r, "frame_odom", r->x, r->y, qz, qw, "odom", r->child_frame, 0);
    publish_hostile(r, "child_agent_99", r->x, r->y, qz, qw, "world", "agent_99", 0);
    publish_hostile(r, "quaternion_norm_2", r->x, r->y, 2.0 * qz, 2.0 * qw, "world", r->child_frame,
                    0);
    publish_hostile(r, "nanosec_1e9", r->x, r->y, qz, qw, "world", r->child_frame, 1000000000U);
    publish_hostile(r, "x_1e12", 1e12, r->y, qz, qw, "world", r->child_frame, 0);
  }
  write_odometry(r, r->x, r->y, qz, qw, "world", r->child_frame, 0);
  if (!first) return;
  const builtin_interfaces_msg_dds__Time_ s = robot_stamp(r);
  fprintf(out, "odom %d %d %u %.17g %.17g %.17g\n", r->agent, s.sec, s.nanosec, r->x, r->y, r->yaw);
  if (r->hostile) {
    publish_hostile(r, "second_pose", r->x + 100.0, r->y, qz, qw, "world", r->child_frame, 0);
  }
}

/* Exact integration of a constant body-frame twist (vx, vy, wz) over T seconds. */
static void integrate(struct robot* r, const geometry_msgs_msg_dds__Twist_* u, double T) {
  const double vx = u->linear.x, vy = u->linear.y, wz = u->angular.z;
  const double c = cos(r->yaw), s = sin(r->yaw);
  if (wz == 0.0) {
    r->x += T * (c * vx - s * vy);
    r->y += T * (s * vx + c * vy);
    return;
  }
  const double yaw1 = r->yaw + wz * T;
  const double ds = sin(yaw1) - s, dc = c - cos(yaw1);
  r->x += (vx * ds - vy * dc) / wz;
  r->y += (vx * dc + vy * ds) / wz;
  r->yaw = yaw1;
}

static int robot_matched(const struct robot* r) {
  dds_publication_matched_status_t pub;
  dds_subscription_matched_status_t sub;
  dds_get_publication_matched_status(r->odom_writer, &pub);
  dds_get_subscription_matched_status(r->cmd_reader, &sub);
  return pub.current_count > 0 && sub.current_count > 0;
}

/* Takes the commands that came: each moves the robot one period on, to the next instant. */
static int robot_step(struct robot* r) {
  void* samples[16];
  dds_sample_info_t infos[16];
  int moved = 0;
  for (;;) {
    memset(samples, 0, sizeof samples);
    const dds_return_t n = dds_take(r->cmd_reader, samples, infos, 16, 16);
    if (n <= 0) return moved;
    for (dds_return_t i = 0; i < n; i++) {
      if (!infos[i].valid_data) continue;
      const geometry_msgs_msg_dds__Twist_* u = samples[i];
      fprintf(out, "cmd %d %lld %.17g %.17g %.17g %.17g %.17g %.17g\n", r->agent, r->commands,
              u->linear.x, u->linear.y, u->linear.z, u->angular.x, u->angular.y, u->angular.z);
      r->commands++;
      moved = 1;
      if (r->free_run) {
        r->twist = *u; /* applied from the next 20 ms on */
        continue;
      }
      integrate(r, u, r->period);
      r->instant++;
      publish_odometry(r, 1);
    }
    dds_return_loan(r->cmd_reader, samples, n);
  }
}

static const char* arg_value(int argc, char** argv, int* i) {
  if (*i + 1 >= argc) {
    fprintf(stderr, "ros2_peer: %s needs a value\n", argv[*i]);
    exit(64);
  }
  return argv[++*i];
}

int main(int argc, char** argv) {
  int domain = -1, agents = 0, robot_id = -1, hostile = 0;
  long long freeze_after = -1;
  int free_run = 0;
  const char *ns = NULL, *log_path = NULL, *trace = NULL;
  double seconds = 120, period = 0, x0 = 0, y0 = 0, yaw0 = 0;
  for (int i = 1; i < argc; i++) {
    if (!strcmp(argv[i], "--domain"))
      domain = atoi(arg_value(argc, argv, &i));
    else if (!strcmp(argv[i], "--ns"))
      ns = arg_value(argc, argv, &i);
    else if (!strcmp(argv[i], "--agents"))
      agents = atoi(arg_value(argc, argv, &i));
    else if (!strcmp(argv[i], "--log"))
      log_path = arg_value(argc, argv, &i);
    else if (!strcmp(argv[i], "--seconds"))
      seconds = atof(arg_value(argc, argv, &i));
    else if (!strcmp(argv[i], "--trace"))
      trace = arg_value(argc, argv, &i);
    else if (!strcmp(argv[i], "--robot"))
      robot_id = atoi(arg_value(argc, argv, &i));
    else if (!strcmp(argv[i], "--period"))
      period = atof(arg_value(argc, argv, &i));
    else if (!strcmp(argv[i], "--x"))
      x0 = atof(arg_value(argc, argv, &i));
    else if (!strcmp(argv[i], "--y"))
      y0 = atof(arg_value(argc, argv, &i));
    else if (!strcmp(argv[i], "--yaw"))
      yaw0 = atof(arg_value(argc, argv, &i));
    else if (!strcmp(argv[i], "--hostile"))
      hostile = 1;
    else if (!strcmp(argv[i], "--freeze-after"))
      freeze_after = atoll(arg_value(argc, argv, &i));
    else if (!strcmp(argv[i], "--free-run"))
      free_run = 1;
    else {
      fprintf(stderr, "ros2_peer: unknown option %s\n", argv[i]);
      return 64;
    }
  }
  if (domain < 0 || ns == NULL || log_path == NULL || agents < 1 || agents > MAX_AGENTS ||
      (robot_id >= 0 && (robot_id >= agents || !(period > 0)))) {
    fprintf(stderr,
            "usage: ros2_peer --domain D --ns NS --agents N --log LOG [--seconds S] [--trace FILE] "
            "[--robot I --period T --x X --y Y --yaw TH [--hostile] [--freeze-after J] "
            "[--free-run]]\n");
    return 64;
  }
  out = fopen(log_path, "w");
  if (out == NULL) {
    perror(log_path);
    return 1;
  }
  signal(SIGTERM, on_signal);
  signal(SIGINT, on_signal);

  /* Fast DDS 2.9 announces its XTypes type information in a form Cyclone 0.10 refuses ("invalid
   * parameter list ... TYPE_INFORMATION"), a warning per endpoint of otaform's own topics: those
   * endpoints are dropped, and must be (their topics are not ROS 2's). Errors only. */
  dds_set_log_mask(DDS_LC_FATAL | DDS_LC_ERROR);
  /* Loopback only, with multicast on it (otaform's udp_loopback discovers by multicast there).
   * SPDPResponseMaxDelay: Cyclone answers a new participant's announcement at once; an answer
   * that comes within a millisecond or so of a Fast DDS 2.9 participant's first announcement is
   * missed, and that participant matches this peer only about 0.9 s later (its next exchange).
   * Measured on 3-agent deployments started beside this peer: without the delay one process
   * matched late in 3 of 6 starts (and a lockstep run, over in 40 ms, lost that agent's topics
   * in 4 of 7 starts without --ros2-wait-subscribers); with it, none in 10 (docs/ros2.md). The
   * tests pass --ros2-wait-subscribers, so they do not depend on it; it only saves the wait. */
  char config[1024];
  snprintf(config, sizeof config,
           "<CycloneDDS><Domain><General><Interfaces>"
           "<NetworkInterface address=\"127.0.0.1\" multicast=\"true\"/>"
           "</Interfaces></General>"
           "<Internal><SPDPResponseMaxDelay>100ms</SPDPResponseMaxDelay></Internal>"
           "%s%s%s</Domain></CycloneDDS>",
           trace ? "<Tracing><Category>discovery</Category><OutputFile>" : "", trace ? trace : "",
           trace ? "</OutputFile></Tracing>" : "");
  check(dds_create_domain((dds_domainid_t)domain, config), "create domain");
  const dds_entity_t pp =
      check(dds_create_participant((dds_domainid_t)domain, NULL, NULL), "create participant");
  dds_guid_t self;
  if (dds_get_guid(pp, &self) != DDS_RETCODE_OK) die("guid", DDS_RETCODE_ERROR);
  fputs("self ", out);
  log_guid(&self);
  fputc('\n', out);
  dds_qos_t* qos = ros2_qos();

  dds_entity_t poses[MAX_AGENTS], references[MAX_AGENTS];
  for (int i = 0; i < agents; i++) {
    char name[64];
    snprintf(name, sizeof name, "agent_%d/pose", i);
    poses[i] =
        check(dds_create_reader(pp, topic(pp, &geometry_msgs_msg_dds__PoseStamped__desc, ns, name),
                                qos, NULL),
              name);
    snprintf(name, sizeof name, "agent_%d/reference", i);
    references[i] =
        check(dds_create_reader(pp, topic(pp, &geometry_msgs_msg_dds__PoseStamped__desc, ns, name),
                                qos, NULL),
              name);
  }
  const dds_entity_t formation =
      check(dds_create_reader(
                pp, topic(pp, &geometry_msgs_msg_dds__PoseArray__desc, ns, "formation"), qos, NULL),
            "formation");
  const dds_entity_t participants =
      check(dds_create_reader(pp, DDS_BUILTIN_TOPIC_DCPSPARTICIPANT, NULL, NULL), "participants");
  const dds_entity_t publications =
      check(dds_create_reader(pp, DDS_BUILTIN_TOPIC_DCPSPUBLICATION, NULL, NULL), "publications");
  const dds_entity_t subscriptions =
      check(dds_create_reader(pp, DDS_BUILTIN_TOPIC_DCPSSUBSCRIPTION, NULL, NULL), "subscriptions");

  struct robot robot;
  memset(&robot, 0, sizeof robot);
  if (robot_id >= 0) {
    robot.agent = robot_id;
    robot.period = period;
    robot.x = x0;
    robot.y = y0;
    robot.yaw = yaw0;
    robot.hostile = hostile;
    robot.freeze_after = freeze_after;
    robot.free_run = free_run;
    snprintf(robot.child_frame, sizeof robot.child_frame, "agent_%d", robot_id);
    char name[64];
    snprintf(name, sizeof name, "agent_%d/odom", robot_id);
    robot.odom_writer = check(
        dds_create_writer(pp, topic(pp, &nav_msgs_msg_dds__Odometry__desc, ns, name), qos, NULL),
        name);
    snprintf(name, sizeof name, "agent_%d/cmd_vel", robot_id);
    robot.cmd_reader = check(
        dds_create_reader(pp, topic(pp, &geometry_msgs_msg_dds__Twist__desc, ns, name), qos, NULL),
        name);
  }

  const dds_time_t end = dds_time() + (dds_duration_t)(seconds * 1e9);
  dds_time_t last_odometry = 0;
  int robot_started = 0;
  while (!stop_requested && dds_time() < end) {
    for (int i = 0; i < agents; i++) {
      pose_kind = "pose";
      drain(poses[i], log_pose_stamped, i);
      pose_kind = "reference";
      drain(references[i], log_pose_stamped, i);
    }
    drain(formation, log_formation, 0);
    drain(participants, log_participant, 0);
    drain(publications, log_endpoint, 1);
    drain(subscriptions, log_endpoint, 0);
    if (robot_id >= 0) {
      if (!robot_started && robot_matched(&robot)) {
        robot_started = 1;
        publish_odometry(&robot, 1);
        last_odometry = dds_time();
      } else if (robot_started && robot.free_run) {
        robot_step(&robot);
        if (dds_time() - last_odometry >= FREE_RUN_STEP_NS) {
          integrate(&robot, &robot.twist, (double)FREE_RUN_STEP_NS * 1e-9);
          robot.free_ns += FREE_RUN_STEP_NS;
          publish_odometry(&robot, 1);
          last_odometry += FREE_RUN_STEP_NS;
        }
      } else if (robot_started) {
        if (robot_step(&robot)) {
          last_odometry = dds_time();
        } else if (dds_time() - last_odometry >= REPEAT_NS) {
          publish_odometry(&robot, 0); /* a late subscriber's repair, as a robot streams */
          last_odometry = dds_time();
        }
      }
    }
    fflush(out);
    dds_sleepfor(DDS_MSECS(2));
  }
  dds_delete_qos(qos);
  dds_delete(pp);
  fclose(out);
  return 0;
}
