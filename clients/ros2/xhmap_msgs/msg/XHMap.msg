# Column-band x disparity-bin histogram of one disparity frame (the XH-map).
std_msgs/Header header
uint32 bands            # column bands
uint32 bins             # disparity bins per band
uint32 band_width       # [px] columns per band
float32 min_disparity   # [px] lower edge of bin 0
float32 max_disparity   # [px] upper edge of the last bin
float32 f               # focal length [px]
float32 t               # baseline [m]
float32 cx              # principal point column [px]
uint32[] counts         # bands * bins, counts[band * bins + bin]
