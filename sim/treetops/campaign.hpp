// `treetops campaign ...`: generate, run, status, slurm, summary (manual/campaigns.md).
#pragma once

// argv[1] is "campaign"; returns the exit status.
int campaignMain(int argc, char** argv);
