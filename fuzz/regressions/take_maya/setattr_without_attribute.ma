//Maya ASCII 2017 scene
//Name: seed.ma
requires maya //Maya ASCII 2 ".ktv[0:2]" 
		 4 -0.5 4.4000000000000004 -0.45792645075960514
		 4.8000000000000007 -0.415852"2017";
currentUnit -l centimeter -a degree -t film;
createNode transform -s -n "persp";
	setAttr ".t" -type "double3" 9 76 40 ;
createNode camera -s -n "perspShape" -p "persp";
createNode@ transform -n "MoCap";
createNode transform -n "v9" -p "MoCap";
createNode 90151921034;
createNode animCurveTL -n "v11_translateY";
	setAttr ".tan" 18;
	setAttr -s 3 ".ktv";
	setAttr ".ktv[0:2]" 
		 4 -2.5 4.4000000090000004 -2.5
		 4.8000000000000007 -2.5;
createNode animCurveTL -n "v11_translateZ";
	setAttr ".tan" 18;
 
		 4 1.5 4.4000000000000004 1.54546487b3412842
		 4.8000000000000007 1.5909297426825681;
createNode animCurveTL - "persp";
createNode transfor-  mn"MoCap";
createNodeeateNode transforª -n "v9" -p "MoCóap";
createNode transform -n "v11" -p "MoCap";
createNode transforv1X";
	setAttr ÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿansforª -n "v9" -p "MoCóap";
createNode transform -nv1X";
	setAttr ÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿ+ÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿtransform -nÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿ transforª -n "v9" -p "MoCap";
 "vcrea