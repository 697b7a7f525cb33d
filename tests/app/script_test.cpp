// The --script parser: what it accepts, and that every mistake names the file and line.
#include "app/script.h"

#include <gtest/gtest.h>

#include "app_test_helpers.h"
#include "core/errors.h"

namespace autocage::app {
namespace {

using test::parse_error;

TEST(ScriptParser, ReadsEveryCommandWithItsArguments) {
  const Script s = parse_script(
      "open assets/bunny.obj\n"
      "set split y,y,x,x\n"
      "run-to hull\n"
      "step\n"
      "step 5\n"
      "back 2\n"
      "play\n"
      "wait-frames 30\n"
      "pause\n"
      "show tree off\n"
      "view iso\n"
      "screenshot shots/a.png --ui\n"
      "export cage.off\n"
      "expect-model bunny.obj\n"
      "expect-stage cage\n"
      "quit\n",
      "demo.txt");
  ASSERT_EQ(s.commands.size(), 16u);
  EXPECT_EQ(s.file, "demo.txt");
  EXPECT_EQ(s.commands[0].kind, CommandKind::Open);
  EXPECT_EQ(s.commands[0].args, std::vector<std::string>{"assets/bunny.obj"});
  EXPECT_EQ(s.commands[1].kind, CommandKind::Set);
  EXPECT_EQ(s.commands[1].args, (std::vector<std::string>{"split", "y,y,x,x"}));
  EXPECT_EQ(s.commands[2].kind, CommandKind::RunTo);
  EXPECT_EQ(s.commands[2].stage, Stage::Hull);
  EXPECT_EQ(s.commands[3].count, 1);
  EXPECT_EQ(s.commands[4].count, 5);
  EXPECT_EQ(s.commands[5].kind, CommandKind::Back);
  EXPECT_EQ(s.commands[5].count, 2);
  EXPECT_EQ(s.commands[6].kind, CommandKind::Play);
  EXPECT_EQ(s.commands[7].count, 30);
  EXPECT_EQ(s.commands[8].kind, CommandKind::Pause);
  EXPECT_EQ(s.commands[9].kind, CommandKind::Show);
  EXPECT_FALSE(s.commands[9].on);
  EXPECT_EQ(s.commands[10].args[0], "iso");
  EXPECT_EQ(s.commands[11].kind, CommandKind::Screenshot);
  EXPECT_TRUE(s.commands[11].on);
  EXPECT_EQ(s.commands[11].args, std::vector<std::string>{"shots/a.png"});
  EXPECT_EQ(s.commands[12].kind, CommandKind::Export);
  EXPECT_EQ(s.commands[13].kind, CommandKind::ExpectModel);
  EXPECT_EQ(s.commands[14].stage, Stage::Cage);
  EXPECT_EQ(s.commands[15].kind, CommandKind::Quit);
  for (const ScriptCommand& c : s.commands) EXPECT_FALSE(c.expect_error);
}

TEST(ScriptParser, SkipsCommentsAndBlankLinesButKeepsLineNumbers) {
  const Script s =
      parse_script("# a demo\n\n   \nrun-to bv   # first the box\n\tstep 2\r\n", "demo.txt");
  ASSERT_EQ(s.commands.size(), 2u);
  EXPECT_EQ(s.commands[0].line, 4);
  EXPECT_EQ(s.commands[0].stage, Stage::Bv);
  EXPECT_EQ(s.commands[1].line, 5);
  EXPECT_EQ(s.commands[1].count, 2);
}

TEST(ScriptParser, QuotesKeepSpacesAndHashes) {
  const Script s = parse_script("open \"my models/bunny #2.obj\"\n", "demo.txt");
  ASSERT_EQ(s.commands.size(), 1u);
  EXPECT_EQ(s.commands[0].args, std::vector<std::string>{"my models/bunny #2.obj"});
  EXPECT_NE(parse_error("open \"unfinished.obj\n"), "");
}

TEST(ScriptParser, ExpectErrorWrapsACommand) {
  const Script s = parse_script("expect-error open broken.obj\nopen good.obj\n", "demo.txt");
  ASSERT_EQ(s.commands.size(), 2u);
  EXPECT_EQ(s.commands[0].kind, CommandKind::Open);
  EXPECT_TRUE(s.commands[0].expect_error);
  EXPECT_EQ(s.commands[0].args, std::vector<std::string>{"broken.obj"});
  EXPECT_FALSE(s.commands[1].expect_error);
  EXPECT_NE(parse_error("expect-error\n"), "");
  EXPECT_NE(parse_error("expect-error expect-error quit\n"), "");
}

TEST(ScriptParser, MistakesNameTheFileAndLine) {
  EXPECT_EQ(parse_error("run-to hull\n\nfly away\n").rfind("demo.txt:3: unknown command 'fly'", 0),
            0u);
  const std::vector<std::string> bad = {
      "open",                  // missing path
      "open a.obj b.obj",      // two paths
      "run-to roof",           // not a stage
      "run-to",                // no stage
      "step two",              // not a count
      "step -1",               // negative
      "back 1.5",              // not whole
      "wait-frames",           // no count
      "show roof on",          // not a layer
      "show cage maybe",       // not on/off
      "screenshot a.jpg",      // PNG only
      "screenshot",            // no path
      "export cage.stl",       // OBJ, OFF or JSON only
      "set",                   // no option
      "set nonsense 3",        // unknown option
      "set bv sphere",         // bad value
      "set step fast",         // not a number
      "set max-iter 2.5",      // not whole
      "set remesh sometimes",  // not on/off
      "quit now",              // takes nothing
      "expect-stage",          // no stage
  };
  for (const std::string& line : bad) {
    const std::string error = parse_error("quit\n" + line + "\n");
    EXPECT_EQ(error.rfind("demo.txt:2: ", 0), 0u) << line << " -> '" << error << "'";
  }
}

TEST(ScriptParser, ReadsTheDeformCommands) {
  const Script s = parse_script(
      "bind mvc\n"
      "bind green\n"
      "select 3 0 12\n"
      "select none\n"
      "move 0.5 -1e-2 3\n"
      "undo\n"
      "reset-deform\n"
      "export-deformed out/deformed.off\n"
      "expect-error select 99999\n",
      "demo.txt");
  ASSERT_EQ(s.commands.size(), 9u);
  EXPECT_EQ(s.commands[0].kind, CommandKind::Bind);
  EXPECT_FALSE(s.commands[0].green);
  EXPECT_TRUE(s.commands[1].green);
  EXPECT_EQ(s.commands[2].kind, CommandKind::Select);
  EXPECT_EQ(s.commands[2].indices, (std::vector<int>{3, 0, 12}));
  EXPECT_TRUE(s.commands[3].indices.empty());
  EXPECT_EQ(s.commands[4].kind, CommandKind::Move);
  EXPECT_DOUBLE_EQ(s.commands[4].vector[0], 0.5);
  EXPECT_DOUBLE_EQ(s.commands[4].vector[1], -0.01);
  EXPECT_DOUBLE_EQ(s.commands[4].vector[2], 3.0);
  EXPECT_EQ(s.commands[5].kind, CommandKind::Undo);
  EXPECT_EQ(s.commands[6].kind, CommandKind::ResetDeform);
  EXPECT_EQ(s.commands[7].kind, CommandKind::ExportDeformed);
  EXPECT_EQ(s.commands[7].args, std::vector<std::string>{"out/deformed.off"});
  EXPECT_TRUE(s.commands[8].expect_error);
  EXPECT_EQ(s.commands[8].indices, std::vector<int>{99999});
}

TEST(ScriptParser, DeformMistakesNameTheFileAndLine) {
  const std::vector<std::string> bad = {
      "bind",                          // no type
      "bind harmonic",                 // not mvc or green
      "bind mvc green",                // one type
      "select",                        // nothing to select
      "select -1",                     // negative index
      "select 1 two",                  // not an index
      "select 1.5",                    // not whole
      "move 1 2",                      // two components
      "move 1 2 3 4",                  // four
      "move 1 x 3",                    // not a number
      "move 1 nan 3",                  // not finite
      "move 1 inf 3",                  // not finite
      "undo 2",                        // takes nothing
      "reset-deform now",              // takes nothing
      "export-deformed",               // no path
      "export-deformed deformed.stl",  // OBJ or OFF only
      "export-deformed report.json",   // not a report
  };
  for (const std::string& line : bad) {
    const std::string error = parse_error("quit\n" + line + "\n");
    EXPECT_EQ(error.rfind("demo.txt:2: ", 0), 0u) << line << " -> '" << error << "'";
  }
}

TEST(ScriptParser, ReadsTheFrameRateCommands) {
  const Script s = parse_script(
      "measure-fps 300\n"
      "measure-fps 1 out/fps.json\n"
      "expect-fps 29.5\n"
      "expect-error expect-fps 1000\n",
      "demo.txt");
  ASSERT_EQ(s.commands.size(), 4u);
  EXPECT_EQ(s.commands[0].kind, CommandKind::MeasureFps);
  EXPECT_EQ(s.commands[0].count, 300);
  EXPECT_EQ(s.commands[0].args, std::vector<std::string>{"300"});
  EXPECT_EQ(s.commands[1].count, 1);
  EXPECT_EQ(s.commands[1].args, (std::vector<std::string>{"1", "out/fps.json"}));
  EXPECT_EQ(s.commands[2].kind, CommandKind::ExpectFps);
  EXPECT_DOUBLE_EQ(s.commands[2].number, 29.5);
  EXPECT_TRUE(s.commands[3].expect_error);
  EXPECT_DOUBLE_EQ(s.commands[3].number, 1000);
}

TEST(ScriptParser, FrameRateMistakesNameTheFileAndLine) {
  const std::vector<std::string> bad = {
      "measure-fps",                 // no frame count
      "measure-fps 0",               // nothing to measure
      "measure-fps -5",              // negative
      "measure-fps many",            // not a count
      "measure-fps 10 fps.txt",      // JSON only
      "measure-fps 10 a.json more",  // one path
      "expect-fps",                  // no minimum
      "expect-fps 0",                // not positive
      "expect-fps fast",             // not a number
      "expect-fps 30 300",           // one number
  };
  for (const std::string& line : bad) {
    const std::string error = parse_error("quit\n" + line + "\n");
    EXPECT_EQ(error.rfind("demo.txt:2: ", 0), 0u) << line << " -> '" << error << "'";
  }
}

TEST(ScriptParser, ReadScriptReportsAMissingFile) {
  EXPECT_THROW(read_script("/nonexistent/dir/script.txt"), IoError);
}

TEST(ScriptParser, ScriptErrorFormatsFileAndLine) {
  const Script s = parse_script("\n\nview iso\n", "walk.txt");
  EXPECT_EQ(script_error(s, s.commands[0], "no such view"), "walk.txt:3: no such view");
}

}  // namespace
}  // namespace autocage::app
