wavetank_add_test(test_report
  SOURCES test_analysis.cpp test_document.cpp test_document_ensemble.cpp test_sweep.cpp
    test_figures.cpp
  LIBS wavetank_report wavetank_twin)
# The two-run campaign (waves, video and twin of two runs): 27 s wall in Release at -j1 on the
# shared machine (load 7-8), over the 20 s of `slow`; its other cases take 1-6 s.
wavetank_add_test(test_campaign_e2e
  SOURCES test_campaign_e2e.cpp
  LIBS nlohmann_json::nlohmann_json
  LABELS e2e
  SLOW_CASES CampaignE2E.TwoRunsLowFidelityRecoverTheTruth)
# The seed ensemble: 3 + 1 low-fidelity twin runs of run 5 plus 2 separate ones, over 20 s.
wavetank_add_test(test_campaign_ensemble
  SOURCES test_campaign_ensemble.cpp
  LIBS wavetank_report wavetank_twin nlohmann_json::nlohmann_json
  LABELS e2e
  SLOW_CASES CampaignEnsemble.ThreeSeedsMatchSeparateTwinRuns)
