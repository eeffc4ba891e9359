// Readers for mission data files: the import CSVs (tracks, poses, dirt) and the ETH/UCY
// `obsmat.txt` pedestrian annotations. All throw InvalidInput naming file and line.
#pragma once

#include <string>
#include <vector>

#include "mapstore/types.h"

namespace cleanmap::missionlog {

// `track_id,t,x,y`
std::vector<maps::Track> ReadTracksCsv(const std::string& path);
// `t,x,y,yaw`
std::vector<maps::Pose> ReadPosesCsv(const std::string& path);
// `t,x,y,score,dirty`
std::vector<maps::DirtObservation> ReadDirtCsv(const std::string& path);

// ETH BIWI / UCY obsmat: `frame ped_id pos_x pos_z pos_y v_x v_z v_y` per row, positions in metres.
// t = start_t + frame * seconds_per_frame (1/15 s for seq_eth, 1/25 s for zara01).
std::vector<maps::Track> ReadObsmat(const std::string& path, double start_t,
                                    double seconds_per_frame);

}  // namespace cleanmap::missionlog
