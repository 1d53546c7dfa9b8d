# How far a node has handled one input stream: every sample up to sequence_number has been applied
# and made durable, rejected, or found a duplicate; mirrors cairn::msg::dds_::StreamSequence_.

uint8 STREAM_KEYFRAMES=0          # the keyframes of robot producer_id
uint8 STREAM_CONSTRAINTS=1        # the constraints produced by producer_id

uint8 stream                      # STREAM_*
int32 producer_id
uint64 sequence_number
