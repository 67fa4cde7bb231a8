#!/usr/bin/python3
# The PyTorch peer of nnet-bench.sh: the same network (conv 128 x 21x8 over
# 21 frames x 40 bins, stride 1 -> 33 positions, SELU, 5 x 1024 SELU, linear
# 512 bottleneck, affine + softmax over the senones), the same minibatch SGD
# with momentum and cross-entropy, on random in-memory data.  Prints
#   train <frames/s>   and   forward <frames/s> (truncated at the bottleneck)
# Threads come from argv; the caller sets OMP_NUM_THREADS etc.
import sys, time
import torch
import torch.nn as nn

threads, senones, batches, mb = int(sys.argv[1]), int(sys.argv[2]), int(sys.argv[3]), 256
torch.set_num_threads(threads)
torch.manual_seed(0)

class AM(nn.Module):
    def __init__(self):
        super().__init__()
        self.conv = nn.Conv2d(1, 128, kernel_size=(21, 8))        # 33 positions
        layers, d = [], 128 * 33
        for _ in range(5):
            layers += [nn.Linear(d, 1024), nn.SELU()]
            d = 1024
        layers += [nn.Linear(1024, 512, bias=False)]
        self.body = nn.Sequential(*layers)
        self.out = nn.Linear(512, senones)
    def bottleneck(self, x):                  # x: (N, 21, 40)
        h = torch.selu(self.conv(x.unsqueeze(1)))               # (N, 128, 1, 33)
        return self.body(h.flatten(1))
    def forward(self, x):
        return self.out(self.bottleneck(x))

model = AM()
opt = torch.optim.SGD(model.parameters(), lr=1e-5, momentum=0.9)
lossf = nn.CrossEntropyLoss(reduction='sum')   # summed over the minibatch, as nnet1
x = torch.randn(batches * mb, 21, 40)
y = torch.randint(0, senones, (batches * mb,))

def step(i):
    xb, yb = x[i * mb:(i + 1) * mb], y[i * mb:(i + 1) * mb]
    opt.zero_grad(set_to_none=True)
    loss = lossf(model(xb), yb)
    loss.backward()
    opt.step()

for i in range(3):
    step(i)
t = time.perf_counter()
for i in range(batches):
    step(i)
print("train %.1f" % (batches * mb / (time.perf_counter() - t)))

with torch.no_grad():
    chunk = 500                                # one utterance of 5 s at a time
    n = (batches * mb // chunk) * chunk
    model.bottleneck(x[:chunk])
    t = time.perf_counter()
    for i in range(0, n, chunk):
        model.bottleneck(x[i:i + chunk])
    print("forward %.1f" % (n / (time.perf_counter() - t)))
