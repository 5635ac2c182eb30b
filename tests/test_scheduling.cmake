# How CTest schedules the suite on two cores.
#
# COST: CTest runs tests in descending cost when it runs them in parallel. A clean build has no
# Testing/Temporary/CTestCostData.txt yet, so without these the end-to-end runs start in test
# order, late, and the last ones run with one core idle. Seconds each in release (a rough order
# is all that matters; CTest's own measurements replace them once a run has recorded them). The
# tests added with add_test (experiment_smoke_suite 93 s, soak_short 60 s) have their COST where
# they are added.
#
# RESOURCE_LOCK threaded_closed_loop: one threaded closed loop at a time. Two of them side by side
# on two cores starve each other's real-time steps (an object loop next to the arm's found a
# spurious object in a clean-clone run at 39e165c); a stepped loop is deterministic and may run
# beside anything.
#
# Included by every test directory's CTestTestfile (tests/CMakeLists.txt); a name that a build
# does not register is ignored.
foreach(entry
    "ClosedLoopTest.GlobalTourCompletesApartmentThreaded 256"
    "ClosedLoopTest.GlobalTourCompletesApartmentStepped 213"
    "ClosedLoopTest.ArmCompletesSimenv1Stepped 145"
    "ClosedLoopTest.ArmCompletesSimenv1Threaded 137"
    "ObjectLoopTest.CombinedFinishesTheObjectsBeforeDistanceToCam 68"
    "ObjectLoopTest.FindsSimenv2sGroupsThreaded 67"
    "ClosedLoopTest.RandomFrontierCompletesSimenv1Threaded 64"
    "TelemetryRunTest.ObjectStatsArriveFromARunWithObjectModeling 61"
    "ClosedLoopTest.DistanceToCamCompletesSimenv1Threaded 53"
    "ControllerTest.TwoProcessesCompleteReducedSimenv1LikeTheInProcessRun 52"
    "ObjectLoopTest.FindsSimenv2sGroupsStepped 36"
    "DdsSecurityTest.TheAuthorisedPairCompletesAndAStrangerIsLockedOut 36"
    "ClosedLoopTest.ArmReplayWithModeledTimingIsBitIdentical 31"
    "ExperimentCommandTest.SmokeSuiteWritesTableCsvAndPlotMatchingEachRun 22"
    "ClosedLoopTest.RandomFrontierCompletesSimenv1Stepped 19"
    "ObjectLoopTest.ABackgroundMapOfAnotherGridIsAOneLineError 13"
    "ResultsTest.KilledWritersLeaveOnlyCompleteFiles 12"
    "ClosedLoopTest.DistanceToCamCompletesSimenv1Stepped 12"
    "ControllerTest.DrivesTheArmWithJointTrajectories 10"
    "ClosedLoopTest.SurfaceWithoutDepthEndsByMeasurabilityInsteadOfLooping 9"
    "InfoTraversalValuationTest.MatchesEq4EvaluatedOnEveryPose 9"
    "ExperimentCommandTest.InterruptStopsAfterTheRunningRunAndStillWritesTheReport 8"
    "ClosedLoopTest.ShortThreadedRunsOfEveryComponent 8"
    "InfoGainValuationReferenceTest.EarlyStoppedRendersGiveTheExactValues 7"
    "ClosedLoopTest.FrontierOnTheBoundsIsViewedBeforeTheRunEnds 6")
  string(REPLACE " " ";" entry "${entry}")
  list(GET entry 0 test)
  list(GET entry 1 cost)
  set_tests_properties("${test}" PROPERTIES COST ${cost})
endforeach()

set_tests_properties(
  ClosedLoopTest.DistanceToCamCompletesSimenv1Threaded
  ClosedLoopTest.RandomFrontierCompletesSimenv1Threaded
  ClosedLoopTest.InjectedFaultsEndTheRunNamingTheComponent
  ClosedLoopTest.ArmCompletesSimenv1Threaded
  ClosedLoopTest.GlobalTourCompletesApartmentThreaded
  ObjectLoopTest.FindsSimenv2sGroupsThreaded
  ClosedLoopTest.ShortThreadedRunsOfEveryComponent
  PROPERTIES RESOURCE_LOCK threaded_closed_loop)
