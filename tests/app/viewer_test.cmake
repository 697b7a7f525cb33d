# Runs the real viewer under Xvfb on a script and checks what it left behind.
# cmake -DCASE=... -DVIEWER=... -DPNG_CHECK=... -DMESH_CHECK=... -DWITH_XVFB=... -DASSETS=...
#   -DWORK_DIR=... [-DFFPROBE=...] -P this
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})

# run_viewer(SCRIPT_TEXT): runs it (with ${viewer_args} if set); sets rc, out, err in the caller.
macro(run_viewer text)
  file(WRITE ${WORK_DIR}/s.txt "${text}")
  execute_process(
    COMMAND sh ${WITH_XVFB} 1280x800x24 ${VIEWER} ${ASSETS}/bunny.obj --script s.txt
      ${viewer_args}
    WORKING_DIRECTORY ${WORK_DIR}
    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 540)
  message(STATUS "exit code ${rc}\nstdout:\n${out}\nstderr:\n${err}")
endmacro()

# count_faces(FILE VAR): the faces of an OBJ file.
macro(count_faces file var)
  file(STRINGS ${file} face_lines REGEX "^f ")
  list(LENGTH face_lines ${var})
endmacro()

macro(expect_exit code)
  if(NOT "${rc}" STREQUAL "${code}")
    message(FATAL_ERROR "the viewer exited with ${rc}, expected ${code}")
  endif()
endmacro()

macro(expect_in text pattern)
  if(NOT "${text}" MATCHES "${pattern}")
    message(FATAL_ERROR "expected output matching '${pattern}'")
  endif()
endmacro()

macro(check_pngs)
  execute_process(COMMAND ${PNG_CHECK} ${ARGN} WORKING_DIRECTORY ${WORK_DIR}
    RESULT_VARIABLE check_rc OUTPUT_VARIABLE check_out ERROR_VARIABLE check_out)
  message(STATUS "png_check:\n${check_out}")
  if(NOT check_rc EQUAL 0)
    message(FATAL_ERROR "the screenshots are missing, blank or the same")
  endif()
endmacro()

# check_mesh(same|moved A B): mesh_check must pass.
macro(check_mesh mode a b)
  execute_process(COMMAND ${MESH_CHECK} ${mode} ${a} ${b} WORKING_DIRECTORY ${WORK_DIR}
    RESULT_VARIABLE mesh_rc OUTPUT_VARIABLE mesh_out ERROR_VARIABLE mesh_out)
  message(STATUS "mesh_check ${mode} ${a} ${b}:\n${mesh_out}")
  if(NOT mesh_rc EQUAL 0)
    message(FATAL_ERROR "mesh_check ${mode} ${b} failed")
  endif()
endmacro()

if(CASE STREQUAL "walkthrough")
  # Every stage, a screenshot of each, history moves, exports, the display and camera commands.
  run_viewer([=[
# walk through every stage of the pipeline
expect-model bunny.obj
expect-stage model
screenshot 0-model.png
run-to bv
expect-stage bv
screenshot 1-bv.png
step
expect-stage tree
screenshot 2-tree.png
run-to hull
expect-stage hull
screenshot 3-hull.png
run-to net
expect-stage net
screenshot 4-net.png
step
expect-stage contract
back
expect-stage net
run-to cage
expect-stage cage
view iso
screenshot 5-cage-iso.png
screenshot 6-cage-ui.png --ui
export cage.obj
export report.json
show model off
view front
screenshot 7-cage-alone.png
back 2
step 2
expect-stage cage
quit
]=])
  expect_exit(0)
  check_pngs(--distinct 0-model.png 1-bv.png 2-tree.png 3-hull.png 4-net.png 5-cage-iso.png
             6-cage-ui.png 7-cage-alone.png)
  file(STRINGS ${WORK_DIR}/cage.obj vertices REGEX "^v ")
  list(LENGTH vertices n)
  if(n LESS 4)
    message(FATAL_ERROR "cage.obj has ${n} vertices")
  endif()
  file(READ ${WORK_DIR}/report.json report)
  expect_in("${report}" "\"parameters\"")
  expect_in("${report}" "\"split\"")
  expect_in("${report}" "\"record\"")
  expect_in("${report}" "\"name\": \"cage\"")

elseif(CASE STREQUAL "decimation")
  # The decimation to the budget, a batch of collapses a step: a step takes faces away, back
  # gives the same cage again, and the history slider (seek) reaches every batch, each with fewer
  # faces than the one before, between the shell and the flips.
  run_viewer([=[
set faces 300
run-to decimate
expect-stage decimate
export a.obj
step
expect-stage decimate
export b.obj
back
expect-stage decimate
export c.obj
run-to cage
expect-stage cage
export report.json
expect-error seek 100000
quit
]=])
  expect_exit(0)
  count_faces(${WORK_DIR}/a.obj a)
  count_faces(${WORK_DIR}/b.obj b)
  if(NOT b LESS a)
    message(FATAL_ERROR "a decimate step went from ${a} to ${b} faces")
  endif()
  check_mesh(same a.obj c.obj)
  # Where the decimate states are in the history: after every state of the stages before.
  file(READ ${WORK_DIR}/report.json report)
  string(JSON stages LENGTH "${report}" stages)
  set(first 0)
  set(count 0)
  math(EXPR last_stage "${stages} - 1")
  foreach(i RANGE ${last_stage})
    string(JSON name GET "${report}" stages ${i} name)
    string(JSON steps GET "${report}" stages ${i} steps)
    if(name STREQUAL "decimate")
      set(count ${steps})
      break()
    endif()
    math(EXPR first "${first} + ${steps}")
  endforeach()
  if(count LESS 10 OR count GREATER 30)
    message(FATAL_ERROR "the decimation took ${count} steps, not 10 to 30")
  endif()
  math(EXPR before "${first} - 1")
  math(EXPR after "${first} + ${count}")
  math(EXPR last "${after} - 1")
  set(script "set faces 300\nrun-to cage\nseek ${before}\nexpect-stage shell\n")
  foreach(i RANGE ${first} ${last})
    string(APPEND script "seek ${i}\nexpect-stage decimate\nexport d${i}.obj\n")
  endforeach()
  string(APPEND script "seek ${after}\nexpect-stage flip\nquit\n")
  run_viewer("${script}")
  expect_exit(0)
  set(previous ${a})
  math(EXPR previous "${previous} + 1")
  foreach(i RANGE ${first} ${last})
    count_faces(${WORK_DIR}/d${i}.obj faces)
    if(NOT faces LESS previous)
      message(FATAL_ERROR "history state ${i} has ${faces} faces, the one before ${previous}")
    endif()
    set(previous ${faces})
  endforeach()
  if(NOT previous EQUAL 300)
    message(FATAL_ERROR "the decimation ended at ${previous} faces, not 300")
  endif()

elseif(CASE STREQUAL "bad_model")
  # A garbage file and a missing one: each shows an error, the bunny stays and still renders.
  file(WRITE ${WORK_DIR}/bad.obj "this is not a mesh\nv 1 2\ngarbage 1 2 3\nf 7 8 9\n")
  run_viewer([=[
run-to hull
expect-error open bad.obj
expect-model bunny.obj
expect-stage hull
expect-error open no-such-model.off
expect-model bunny.obj
screenshot after-ui.png --ui
screenshot after.png
quit
]=])
  expect_exit(0)
  expect_in("${err}" "bad\\.obj")
  expect_in("${err}" "no-such-model\\.off")
  check_pngs(--distinct after.png after-ui.png)

elseif(CASE STREQUAL "failing_command")
  # A command that fails at run time: "error: FILE:LINE: message" and a non-zero exit.
  run_viewer("run-to bv\n# a comment\nview nowhere\nscreenshot never.png\nquit\n")
  expect_exit(1)
  expect_in("${err}" "error: s\\.txt:3: ")
  if(EXISTS ${WORK_DIR}/never.png)
    message(FATAL_ERROR "the script went on after a failing command")
  endif()

elseif(CASE STREQUAL "must_show")
  run_viewer("run-to hull\nscreenshot a.png\nrun-to cage\nscreenshot b.png\nquit\n")
  expect_exit(0)
  check_pngs(--distinct a.png b.png)

elseif(CASE STREQUAL "bad_script")
  # Rejected before any window opens: exit code 2 and the line of the mistake.
  run_viewer("run-to hull\nfrobnicate 3\nquit\n")
  expect_exit(2)
  expect_in("${err}" "error: s\\.txt:2: unknown command 'frobnicate'")
  run_viewer("step two\n")
  expect_exit(2)
  expect_in("${err}" "error: s\\.txt:1: ")

elseif(CASE STREQUAL "deform")
  # Bind, move some cage vertices, export; undo, export again: the model follows the cage and
  # comes back exactly.
  run_viewer([=[
set target-edge 0.1
run-to cage
bind mvc
view front
screenshot rest.png
select 0 1 2 3
move 0.8 1.0 -0.5
select 5
move 0 1.5 0
screenshot moved.png
export-deformed moved.obj
undo
undo
export-deformed back.obj
bind green
select 0 1 2
move 1 0 0
export-deformed green.obj
reset-deform
export-deformed green-back.obj
quit
]=])
  expect_exit(0)
  check_pngs(--distinct rest.png moved.png)
  check_mesh(moved ${ASSETS}/bunny.obj moved.obj)
  check_mesh(same ${ASSETS}/bunny.obj back.obj)
  check_mesh(moved ${ASSETS}/bunny.obj green.obj)
  check_mesh(same ${ASSETS}/bunny.obj green-back.obj)

elseif(CASE STREQUAL "deform_errors")
  # Each deform command fails cleanly before there is a cage or a binding, or with a bad index;
  # another pipeline state drops the binding.
  run_viewer([=[
expect-error bind mvc
expect-error select 0
expect-error move 1 0 0
expect-error undo
expect-error export-deformed early.obj
set target-edge 0.1
run-to cage
expect-error move 1 0 0
expect-error export-deformed unbound.obj
bind mvc
expect-error select 0 100000
expect-error move 1 0 0
expect-error undo
select 0 1
move 1 1 1
export-deformed bound.obj
# another pipeline state: the binding is gone and the model is back undeformed
back
step
expect-stage cage
expect-error export-deformed stale.obj
expect-error move 1 0 0
screenshot after-back.png
bind mvc
screenshot rebound.png
export-deformed rebound.obj
select none
quit
]=])
  expect_exit(0)
  expect_in("${err}" "out of range")
  expect_in("${err}" "no cage yet")
  expect_in("${err}" "not bound")
  check_mesh(moved ${ASSETS}/bunny.obj bound.obj)
  check_mesh(same ${ASSETS}/bunny.obj rebound.obj)  # the new binding starts at rest
  check_pngs(after-back.png rebound.png)
  if(EXISTS ${WORK_DIR}/early.obj OR EXISTS ${WORK_DIR}/unbound.obj OR EXISTS ${WORK_DIR}/stale.obj)
    message(FATAL_ERROR "a failing export-deformed wrote a file")
  endif()

elseif(CASE STREQUAL "fps")
  # measure-fps times frames while the contraction plays and reports a positive rate at the
  # window's size; expect-fps checks it (no real threshold: the machine is shared).
  set(viewer_args --size 640x480)
  run_viewer([=[
expect-error expect-fps 1
run-to net
play
measure-fps 40 fps.json
expect-fps 0.01
expect-error expect-fps 100000
quit
]=])
  expect_exit(0)
  expect_in("${out}" "fps: mean [0-9.]+ fps [(][0-9.]+ ms[)], p5 [0-9.]+ fps")
  expect_in("${out}" "40 frames, [0-9]+ while playing, [0-9]+ new states, at 640x480")
  expect_in("${err}" "expected at least 100000 fps, but measure-fps gave a mean of")
  file(READ ${WORK_DIR}/fps.json fps)
  expect_in("${fps}" "\"frames\": 40,")
  expect_in("${fps}" "\"width\": 640,")
  expect_in("${fps}" "\"mean_fps\": ([1-9][0-9]*[.]|0[.]0*[1-9])")
  # A rate that is not reached fails the script like any expectation.
  run_viewer("measure-fps 5\nexpect-fps 100000\nquit\n")
  expect_exit(1)
  expect_in("${err}" "error: s[.]txt:2: expected at least 100000 fps")

elseif(CASE STREQUAL "teach")
  # A vertex picked and each overlay on, in the contraction: every picture differs from the plain
  # view where the viewer says it drew, and nowhere else; unpicking gives the plain view back.
  # And stills larger than the window, and the paper's figure from the viewer.
  run_viewer([=[
run-to contract
step 3
screenshot plain.png
pick 40
screenshot pick.png
pick none
screenshot unpicked.png
overlay distance on
screenshot distance.png
overlay distance off
overlay energy on
screenshot energy.png
overlay energy off
overlay refused on
screenshot refused.png
overlay refused off
overlay tree-depth on 2
screenshot tree-depth.png
overlay tree-depth off
pick 40
screenshot big.png --size 2600x1700
screenshot big-ui.png --ui --size 1920x1200
figure fig.png --size 900x600
quit
]=])
  expect_exit(0)
  foreach(what pick distance energy refused tree-depth)
    if(what STREQUAL "pick")
      string(REGEX MATCH "pick 40: drawn in ([0-9]+,[0-9]+-[0-9]+,[0-9]+)" found "${out}")
    else()
      string(REGEX MATCH "overlay ${what}: drawn in ([0-9]+,[0-9]+-[0-9]+,[0-9]+)" found "${out}")
    endif()
    if(NOT found)
      message(FATAL_ERROR "the viewer did not say where it drew ${what}")
    endif()
    check_pngs(--differ-in ${CMAKE_MATCH_1} plain.png ${what}.png)
  endforeach()
  check_pngs(--same plain.png unpicked.png)
  check_pngs(--size 2600x1700 big.png)
  check_pngs(--size 1920x1200 big-ui.png)
  check_pngs(--size 900x600 fig.png)

elseif(CASE STREQUAL "teach_decimation")
  # The overlays of the shell's path: its cells during the contraction, the next collapses and a
  # picked vertex's collapses during the decimation.
  run_viewer([=[
set faces 300
run-to contract
screenshot plain.png
overlay voxels on
screenshot voxels.png
overlay voxels off
run-to decimate
step 2
screenshot plain-decimate.png
overlay collapse on
screenshot collapse.png
overlay collapse off
pick 5
screenshot pick.png
quit
]=])
  expect_exit(0)
  string(REGEX MATCH "overlay voxels: drawn in ([0-9]+,[0-9]+-[0-9]+,[0-9]+)" found "${out}")
  check_pngs(--differ-in ${CMAKE_MATCH_1} plain.png voxels.png)
  string(REGEX MATCH "overlay collapse: drawn in ([0-9]+,[0-9]+-[0-9]+,[0-9]+)" found "${out}")
  check_pngs(--differ-in ${CMAKE_MATCH_1} plain-decimate.png collapse.png)
  string(REGEX MATCH "pick 5: drawn in ([0-9]+,[0-9]+-[0-9]+,[0-9]+)" found "${out}")
  check_pngs(--differ-in ${CMAKE_MATCH_1} plain-decimate.png pick.png)

elseif(CASE STREQUAL "teach_errors")
  # Bad arguments fail with one line and leave the view as it was.
  run_viewer([=[
expect-error pick 0
run-to contract
pick 3
screenshot before.png
expect-error pick 100000
expect-error record /no/such/folder/out.mp4
expect-error record stop
expect-error figure /no/such/folder/fig.png
screenshot after.png
quit
]=])
  expect_exit(0)
  expect_in("${err}" "pick: the model state has no net or cage")
  expect_in("${err}" "pick: vertex 100000 is out of range: the contract mesh has [0-9]+ vertices")
  expect_in("${err}" "/no/such/folder/out.mp4")
  expect_in("${err}" "record stop: not recording")
  check_pngs(--same before.png after.png)
  if(EXISTS /no/such/folder)
    message(FATAL_ERROR "a failing command made a folder")
  endif()
  # Caught before anything runs: an unknown overlay, a recording of an unknown kind.
  run_viewer("run-to hull\noverlay sparkle on\nquit\n")
  expect_exit(2)
  expect_in("${err}" "error: s\\.txt:2: unknown overlay 'sparkle' \\(overlays: distance, energy")
  run_viewer("record out.avi\n")
  expect_exit(2)
  expect_in("${err}" "error: s\\.txt:1: record: 'out.avi' must end in .mp4")
  run_viewer("overlay energy on 3\n")
  expect_exit(2)
  expect_in("${err}" "only tree-depth takes a depth")

elseif(CASE STREQUAL "record")
  # Every new state shown is one frame, however it is reached: step N, back N, play, run-to.
  # The hull's path (no face budget) has some 70 contraction iterations.
  run_viewer([=[
run-to contract
record out.mp4
step 40
record stop
record out.gif
back 40
record stop
record frames/
step 40
record stop
record small.mp4 --size 640x480 --fps 25
step 10
record stop
back 30
record play/
play
wait-frames 30
pause
record stop
seek 20
record run-to/
run-to cage
record stop
quit
]=])
  expect_exit(0)
  foreach(kind out.mp4 out.gif frames/)
    string(REGEX MATCH "record: ([0-9]+) frames of the states [0-9]+ to [0-9]+ to ${kind}" found
      "${out}")
    if(NOT CMAKE_MATCH_1 EQUAL 40)
      message(FATAL_ERROR "${kind}: '${found}', not 40 frames")
    endif()
  endforeach()
  file(GLOB frames ${WORK_DIR}/frames/frame-*.png)
  list(LENGTH frames n)
  if(NOT n EQUAL 40)
    message(FATAL_ERROR "frames/ has ${n} PNG files, not 40")
  endif()
  check_pngs(--size 1280x800 frames/frame-00001.png frames/frame-00040.png)
  # play and run-to: one frame for each state from the first to the last, none skipped.
  foreach(kind play run-to)
    string(REGEX MATCH "record: ([0-9]+) frames of the states ([0-9]+) to ([0-9]+) to ${kind}/"
      found "${out}")
    if(NOT found)
      message(FATAL_ERROR "no summary of the ${kind} recording")
    endif()
    math(EXPR states "${CMAKE_MATCH_3} - ${CMAKE_MATCH_2} + 1")
    file(GLOB frames ${WORK_DIR}/${kind}/frame-*.png)
    list(LENGTH frames n)
    if(NOT n EQUAL CMAKE_MATCH_1 OR NOT n EQUAL states OR n LESS 5)
      message(FATAL_ERROR "${kind}: ${n} files, ${CMAKE_MATCH_1} frames, ${states} states")
    endif()
  endforeach()
  if(FFPROBE)
    foreach(video out.mp4:40:1280x800 out.gif:40:1280x800 small.mp4:10:640x480)
      string(REPLACE ":" ";" parts ${video})
      list(GET parts 0 file)
      list(GET parts 1 count)
      list(GET parts 2 size)
      execute_process(COMMAND ${FFPROBE} -v error -count_frames -select_streams v:0
          -show_entries stream=nb_read_frames,width,height -of csv=p=0 ${file}
        WORKING_DIRECTORY ${WORK_DIR} OUTPUT_VARIABLE probed RESULT_VARIABLE probe_rc)
      string(STRIP "${probed}" probed)
      string(REPLACE "x" "," size ${size})
      message(STATUS "ffprobe ${file}: ${probed}")
      if(NOT probe_rc EQUAL 0 OR NOT probed STREQUAL "${size},${count}")
        message(FATAL_ERROR "${file}: ffprobe reads '${probed}', not ${size},${count}")
      endif()
    endforeach()
  else()
    message(STATUS "ffprobe not found: the videos are not read back")
  endif()

else()
  message(FATAL_ERROR "unknown CASE '${CASE}'")
endif()
