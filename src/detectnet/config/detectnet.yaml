# Parameters of detectnet_ros_node.py (node detectnet), loaded by launch/detectnet.launch and the
# scenario launch files.
model_name: nanodet            # built-in model: nanodet (models/nanodet.onnx, 416x416) or nanodet-int8 (models/nanodet_int8_320x256.onnx); alias: ssd-mobilenet-v2
model_path: ""                 # your own NanoDet export instead (.onnx, or TorchScript .pt/.ts/.jit); "" = model_name's file
class_labels_path: ""          # label file, one name per line, line index = class id; "" = data/ssd_coco_labels.txt
overlay_flags: "box,labels,conf"  # what the overlay draws: tokens box, labels, conf; or none
input_topic: camera/image_raw  # camera images in (bgr8, rgb8, bgra8, rgba8, mono8)
publish_empty: true            # publish an empty Detection2DArray when nothing is seen (false = like the reference: nothing)
nms_iou: 0.6                   # boxes of one class overlapping more than this IoU (0..1) are merged
max_detections: 100            # most detections per frame
backend: auto                  # auto (jetson_inference when NVIDIA's bindings import, else by file extension: .onnx -> onnxruntime, .pt/.ts -> torch), onnxruntime, torch, jetson_inference
threads: 2                     # CPU threads of the inference backend (a JetBot and a 2-core PC have few cores); 0 = every core but one, kept on those cores
input_width: 0                 # px, network input width (multiple of 32); 0 with input_height 0 = the model file's size
input_height: 0                # px, network input height (multiple of 32); e.g. 320x256 takes a 4:3 frame with little padding
max_rate: 0                    # Hz, most frames processed a second (the newest is taken); 0 = as fast as frames come
device: cpu                    # cpu or cuda (falls back to cpu when no GPU is available)
