# Which label each GoogleTest suite carries (tests/CMakeLists.txt): unit and cli as gtest
# filter patterns, not listed: engine. Slow (exact test names): a test over about 10 s in
# Release on 2 cores (Testing/Temporary/CTestCostData.txt after a full run).

set(BIPED_TESTS_UNIT
  Model.* Linearize.* Impact.* Relative.* Rotor.* Rabbit.* Presets.* Plant.* TwoFootTouchdown.* DoubleSupport.*
  WaveletBank.* Wnn.* Ctc.* Smc.* HybridSmc.* Controllers.* CtcIntegral.* AdaptiveSmc.* SuperTwisting.*
  Metrics.* Gait.* BezierGait.* ReferenceTable.* Sensing.* Actuation.* Schema.* SchemaSet.* ScenarioYaml.*
  LoaderMessages.* LoaderFuzz.* DesignKernels.* Layering.* DocsLinks.* Smoke.* ControllerRegistry.*
  TuneSpec.* TuneOutput.* PlainTwin.* Determinism.* DesignStarts.*)

set(BIPED_TESTS_CLI
  Cli.* CliAnimate.* CliCompare.* CliDesign.* CliReproduce.* CliRun.* CliRunWalk.* CliView.* CampaignCli.*
  FairTuningScript.* Figures.* FiguresCli.* FiguresFromReproduce.* Firsts/FolderOwners.* FolderOwnersResume.*
  GnuplotEscaping.* RunProcess.* Names/HostilePath.* LoaderDocs.* LoaderDocsYaml.* LoaderLimits.*
  OutputFailure.* OutputOwnership.* PaperFigures.* PaperFiguresFromReproduce.* SchemaDoc.* SensingCli.*
  TuneCli.* TuneHostile.* VectorPath.* EnvironmentCli.* SweepGrid.* CliSet.* CliDesignStarts.*)

set(BIPED_TESTS_SLOW_ENGINE
  Walking.ShippedNominalHybridSmcWalks50StepsOntoAStableLimitCycle
  Walking.ReturnMapFixedPointIsStableForNominalCtc)

set(BIPED_TESTS_SLOW_CLI
  TuneCli.ShippedTuneSmcImprovesWithBudget200
  FairTuningScript.AnInterruptedValidationStopsTheScriptAndTheNextRunResumesIt
  CliDesign.ASweepDesignsEveryValueFromThePreviousOneAndWritesAFolderPerValue)
