// What the viewer teaches with, without a window: the script's new commands, the worker's
// teaching data and its queue of states while recording, and the recorder's files.
#include "app/teach.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "app/recorder.h"
#include "app/script.h"
#include "app/worker.h"
#include "app_test_helpers.h"
#include "core/errors.h"
#include "core/mesh_io.h"

namespace autocage::app {
namespace {

namespace fs = std::filesystem;

using test::kBunny;
using test::make;
using test::open_request;
using test::parse_error;
using test::wait_for;

TEST(TeachScript, ReadsPickOverlayRecordFigureAndSizes) {
  const Script s = parse_script(
      "pick 12\n"
      "pick none\n"
      "overlay distance on\n"
      "overlay tree-depth on 3\n"
      "overlay voxels off\n"
      "record out.mp4 --fps 25 --size 640x480 --ui\n"
      "record frames/\n"
      "record stop\n"
      "figure fig.png --size 900x600\n"
      "figure fig.png\n"
      "screenshot big.png --size 4000x3000\n",
      "demo.txt");
  ASSERT_EQ(s.commands.size(), 11u);
  EXPECT_EQ(s.commands[0].kind, CommandKind::Pick);
  EXPECT_EQ(s.commands[0].count, 12);
  EXPECT_EQ(s.commands[1].count, -1);
  EXPECT_EQ(s.commands[2].kind, CommandKind::Overlay);
  EXPECT_EQ(static_cast<Overlay>(s.commands[2].overlay), Overlay::Distance);
  EXPECT_TRUE(s.commands[2].on);
  EXPECT_EQ(s.commands[2].count, -1);
  EXPECT_EQ(static_cast<Overlay>(s.commands[3].overlay), Overlay::TreeDepth);
  EXPECT_EQ(s.commands[3].count, 3);
  EXPECT_FALSE(s.commands[4].on);
  const ScriptCommand& record = s.commands[5];
  EXPECT_EQ(record.kind, CommandKind::Record);
  EXPECT_EQ(record.args, std::vector<std::string>{"out.mp4"});
  EXPECT_EQ(record.number, 25);
  EXPECT_EQ(record.width, 640);
  EXPECT_EQ(record.height, 480);
  EXPECT_TRUE(record.on);
  EXPECT_EQ(s.commands[6].number, 10);  // the default rate
  EXPECT_EQ(s.commands[6].width, 0);
  EXPECT_EQ(s.commands[7].count, 0);  // stop
  EXPECT_EQ(s.commands[8].width, 900);
  EXPECT_EQ(s.commands[9].width, 1800);  // the figure's default
  EXPECT_EQ(s.commands[9].height, 1200);
  EXPECT_EQ(s.commands[10].width, 4000);
  EXPECT_FALSE(s.commands[10].on);
}

TEST(TeachScript, RejectsBadArgumentsWithTheLine) {
  EXPECT_NE(parse_error("step\noverlay sparkle on\n").find("demo.txt:2: unknown overlay 'sparkle'"),
            std::string::npos);
  EXPECT_NE(parse_error("overlay energy maybe\n").find("is not on or off"), std::string::npos);
  EXPECT_NE(parse_error("overlay energy on 2\n").find("only tree-depth"), std::string::npos);
  EXPECT_NE(parse_error("pick -3\n").find("not a count"), std::string::npos);
  EXPECT_NE(parse_error("pick\n").find("pick I | pick none"), std::string::npos);
  EXPECT_NE(parse_error("record out.avi\n").find("must end in .mp4"), std::string::npos);
  EXPECT_NE(parse_error("record out.mp4 --fps 0\n").find("not in 0.1..240"), std::string::npos);
  EXPECT_NE(parse_error("record out.mp4 --size 9000x10\n").find("sides 1 to 8192"),
            std::string::npos);
  EXPECT_NE(parse_error("record out.mp4 --speed 3\n").find("unknown flag '--speed'"),
            std::string::npos);
  EXPECT_NE(parse_error("screenshot a.png --size\n").find("--size needs a value"),
            std::string::npos);
  EXPECT_NE(parse_error("figure fig.jpg\n").find("must end in .png"), std::string::npos);
  EXPECT_NE(parse_error("figure fig.png --size 50x50\n").find("at least 96x64"), std::string::npos);
}

TEST(TeachNames, OverlaysAndDirections) {
  for (int i = 0; i < kOverlayCount; ++i) {
    EXPECT_EQ(parse_overlay(overlay_name(static_cast<Overlay>(i))), static_cast<Overlay>(i));
  }
  EXPECT_THROW(parse_overlay("Distance"), OptionError);
  Candidate c;
  EXPECT_EQ(direction_label(c), "stay");
  c.direction = 0;
  EXPECT_EQ(direction_label(c), "(-1, -1, -1)");
  c.direction = 12;
  EXPECT_EQ(direction_label(c), "(0, 0, -1)");
  c.direction = 13;
  EXPECT_EQ(direction_label(c), "(0, 0, +1)");
  c.direction = 25;
  EXPECT_EQ(direction_label(c), "(+1, +1, +1)");
}

// The teaching data of a contraction state: the picked vertex's candidates, what the last
// iteration did to it, and the overlays' figures for every vertex.
TEST(Teach, ExplainsThePickedVertexAndFillsTheOverlays) {
  Pipeline p(read_mesh(kBunny));
  p.run_to(Stage::Contract);
  for (int i = 0; i < 3; ++i) p.step();
  TeachRequest request;
  request.pick = 7;
  for (Overlay o : {Overlay::Distance, Overlay::Energy, Overlay::Refused}) {
    request.overlays[static_cast<int>(o)] = true;
  }
  const Teach t = teach_state(p, request);
  const size_t n = p.state().cage->V.size();
  ASSERT_TRUE(t.picked);
  EXPECT_EQ(t.picked->vertex, 7);
  EXPECT_EQ(t.picked->position, p.state().cage->V[7]);
  ASSERT_TRUE(t.picked->next && t.picked->last);
  EXPECT_EQ(t.picked->next->position, t.picked->position);
  EXPECT_FALSE(t.picked->last_outcome.empty());
  // Where the last iteration's explanation says the vertex went, it is (or it says why not).
  const VertexExplanation& last = *t.picked->last;
  if (last.candidates[last.chosen].position == t.picked->position) {
    EXPECT_EQ(t.picked->last_outcome.rfind("it moved", 0), 0u) << t.picked->last_outcome;
  }
  ASSERT_TRUE(t.distances && t.energies && t.refusals);
  EXPECT_EQ(t.distances->size(), n);
  EXPECT_EQ(t.energies->size(), n);
  EXPECT_EQ(t.refusals->size(), n);
  for (double d : *t.distances) EXPECT_GT(d, 0);
  // Nothing asked, nothing made.
  const Teach none = teach_state(p, TeachRequest{});
  EXPECT_FALSE(none.picked || none.distances || none.energies || none.refusals);
  // A vertex beyond the mesh is not picked; a state before the net has nothing to pick.
  request.pick = static_cast<int>(n);
  EXPECT_FALSE(teach_state(p, request).picked);
  p.seek(1);
  request.pick = 0;
  EXPECT_FALSE(teach_state(p, request).picked);
}

TEST(Teach, DescribesWhatTheIterationDid) {
  VertexExplanation e;
  e.position = Vec3::Zero();
  for (int k = 0; k < 26; ++k) {
    e.candidates[k].direction = k;
    e.candidates[k].position = Vec3(k + 1, 0, 0);
    e.candidates[k].total = 10 + k;
  }
  e.candidates[26].total = 5;
  e.chosen = 26;
  EXPECT_EQ(describe_outcome(e, Vec3::Zero()), "it stayed: no candidate lowers its energy");
  e.candidates[3].improves = true;
  e.candidates[3].total = 4;
  e.candidates[3].verdict = CandidateVerdict::TooNear;
  EXPECT_NE(describe_outcome(e, Vec3::Zero())
                .find("were refused (the best one closer than the "
                      "clearance)"),
            std::string::npos);
  e.candidates[4].improves = true;
  e.candidates[4].total = 4.5;
  e.candidates[4].verdict = CandidateVerdict::Chosen;
  e.chosen = 4;
  EXPECT_NE(describe_outcome(e, e.candidates[4].position).find("candidate no. 2"),
            std::string::npos);
  EXPECT_NE(describe_outcome(e, Vec3::Zero()).find("undone by the joint check"), std::string::npos);
  e.waiting = true;
  EXPECT_EQ(describe_outcome(e, Vec3::Zero()).rfind("it waited", 0), 0u);
}

TEST(TeachWorker, AnswersTheTeachRequestForEachState) {
  Worker worker;
  wait_for(worker, worker.post(open_request(kBunny)));
  Request run = make(Request::Kind::RunTo);
  run.stage = Stage::Contract;
  wait_for(worker, worker.post(run));
  Request teach = make(Request::Kind::Teach);
  teach.teach.pick = 3;
  teach.teach.overlays[static_cast<int>(Overlay::Distance)] = true;
  Snapshot s = wait_for(worker, worker.post(teach));
  EXPECT_EQ(s.teach.request, teach.teach);
  ASSERT_TRUE(s.teach.picked);
  EXPECT_EQ(s.teach.picked->position, s.state.cage->V[3]);
  ASSERT_TRUE(s.teach.distances);
  // Another state: the data follows it.
  Request step = make(Request::Kind::Step);
  s = wait_for(worker, worker.post(step));
  ASSERT_TRUE(s.teach.picked);
  EXPECT_EQ(s.teach.picked->position, s.state.cage->V[3]);
  EXPECT_TRUE(s.teach.picked->last);
}

// While recording, every state the pipeline goes through is queued for the view, in order,
// however it was reached; the newest snapshot is never ahead of the queue.
TEST(TeachWorker, QueuesEveryNewStateWhileRecording) {
  Worker worker;
  wait_for(worker, worker.post(open_request(kBunny)));
  Request run = make(Request::Kind::RunTo);
  run.stage = Stage::Contract;
  wait_for(worker, worker.post(run));
  Snapshot s;
  while (worker.next_snapshot(&s)) {
  }
  const size_t start = s.cursor;
  // Each request waits for the one before (a newer request interrupts a run of steps).
  Request record = make(Request::Kind::Record);
  record.on = true;
  wait_for(worker, worker.post(record));
  Request step = make(Request::Kind::Step);
  step.count = 12;
  wait_for(worker, worker.post(step));
  Request back = make(Request::Kind::Back);
  back.count = 5;
  wait_for(worker, worker.post(back));
  record.on = false;
  wait_for(worker, worker.post(record));
  wait_for(worker, worker.post(step));  // not recorded
  std::vector<size_t> cursors;
  while (worker.next_snapshot(&s)) {
    EXPECT_TRUE(s.recording);
    cursors.push_back(s.cursor);
  }
  ASSERT_EQ(cursors.size(), 17u);
  for (size_t i = 0; i < 12; ++i) EXPECT_EQ(cursors[i], start + 1 + i);
  for (size_t i = 0; i < 5; ++i) EXPECT_EQ(cursors[12 + i], start + 11 - i);
  EXPECT_FALSE(s.recording);
}

TEST(TeachWorker, MakesTheFiguresStates) {
  Worker worker;
  Request open = open_request(kBunny);
  open.options.net.target_edge = 0.1;
  wait_for(worker, worker.post(open));
  const Snapshot s = wait_for(worker, worker.post(make(Request::Kind::Figure)));
  ASSERT_TRUE(s.figure);
  EXPECT_EQ(s.figure_serial, 1u);
  for (int i = 0; i < render::kFigurePanels; ++i) {
    EXPECT_EQ((*s.figure)[i].stage, render::figure_stage(i));
  }
  EXPECT_EQ(s.cursor, 0u);  // the view stays where it was
}

render::Image flat_image(int w, int h, uint8_t shade) {
  render::Image im;
  im.width = w;
  im.height = h;
  im.rgba.assign(static_cast<size_t>(w) * h * 4, shade);
  return im;
}

TEST(Recorder, WritesNumberedPngFilesIntoAFolder) {
  const std::string dir = ::testing::TempDir() + "/teach_test_frames/";
  fs::remove_all(dir);
  EXPECT_EQ(record_format(dir), RecordFormat::Png);
  Recorder r(dir, 10);
  EXPECT_EQ(r.encoder(), "PNG files");
  for (int i = 0; i < 3; ++i) r.add(flat_image(16, 8, static_cast<uint8_t>(40 * i)));
  EXPECT_THROW(r.add(flat_image(8, 8, 0)), IoError);  // another size
  EXPECT_EQ(r.finish(), 3);
  EXPECT_TRUE(fs::exists(dir + "frame-00001.png"));
  EXPECT_TRUE(fs::exists(dir + "frame-00003.png"));
  EXPECT_FALSE(fs::exists(dir + "frame-00004.png"));
}

TEST(Recorder, RefusesWhatItCannotWrite) {
  EXPECT_THROW(record_format("out.avi"), OptionError);
  EXPECT_THROW(Recorder("/no/such/folder/out.mp4", 10), IoError);
  EXPECT_THROW(Recorder(::testing::TempDir() + "/x.mp4", 0), OptionError);
  // Nothing recorded: an error, and no file.
  const std::string path = ::testing::TempDir() + "/teach_test_empty.gif";
  std::remove(path.c_str());
  try {
    Recorder r(path, 10);
    EXPECT_THROW(r.finish(), Error);
  } catch (const IoError&) {
    // no ffmpeg here: the video formats are refused up front
  }
  EXPECT_FALSE(fs::exists(path));
  EXPECT_FALSE(fs::exists(path + ".part"));
}

TEST(Recorder, EncodesAVideoWithFfmpeg) {
  if (std::system("command -v ffmpeg > /dev/null 2>&1") != 0) GTEST_SKIP() << "no ffmpeg";
  const std::string path = ::testing::TempDir() + "/teach_test.mp4";
  std::remove(path.c_str());
  {
    Recorder r(path, 10);
    for (int i = 0; i < 7; ++i) r.add(flat_image(33, 21, static_cast<uint8_t>(30 * i)));
    EXPECT_FALSE(fs::exists(path));  // only once it is finished
    EXPECT_EQ(r.finish(), 7);
  }
  ASSERT_TRUE(fs::exists(path));
  EXPECT_FALSE(fs::exists(path + ".part"));
  if (std::system("command -v ffprobe > /dev/null 2>&1") != 0) return;
  const std::string out = ::testing::TempDir() + "/teach_test_probe.txt";
  const std::string cmd =
      "ffprobe -v error -count_frames -select_streams v:0 -show_entries "
      "stream=nb_read_frames,width,height -of csv=p=0 '" +
      path + "' > '" + out + "'";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  std::FILE* f = std::fopen(out.c_str(), "r");
  ASSERT_TRUE(f);
  int w = 0, h = 0, frames = 0;
  EXPECT_EQ(std::fscanf(f, "%d,%d,%d", &w, &h, &frames), 3);
  std::fclose(f);
  EXPECT_EQ(w, 34);  // padded to even sides for H.264
  EXPECT_EQ(h, 22);
  EXPECT_EQ(frames, 7);
  // Abandoned: ffmpeg stopped, nothing left.
  const std::string abandoned = ::testing::TempDir() + "/teach_test_abandoned.mp4";
  {
    Recorder r(abandoned, 10);
    r.add(flat_image(16, 16, 0));
  }
  EXPECT_FALSE(fs::exists(abandoned));
  EXPECT_FALSE(fs::exists(abandoned + ".part"));
}

}  // namespace
}  // namespace autocage::app
